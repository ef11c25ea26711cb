#!/usr/bin/env node
// The SSD face detector fixture: @vladmandic/face-api's own SsdMobilenetv1 runs in TF.js
// (pure-JS CPU backend), so that percept's OpenCV DNN build of the same network
// (reid::SsdFaceDetector) can be checked against the library's output
// (tests/reid/SsdFaceDetectorTest.cpp).
//
//   node face-detector.js FACE_API_MODEL_DIR OUT.json PHOTO.jpg...
//
// Two kinds of input, both given to the library as tensors:
//   - "synthetic": a 211 x 157 RGB image of integers v(x, y, c) = (7x + 13y + 50c + 3 ((x y) mod 31)) mod 256
//     (percept regenerates it exactly): the score and decoded box of every 7th anchor, before
//     suppression (the whole network and the box decoding, on identical pixels);
//   - each photo: the faces locateFaces returns (score >= 0.5, boxes in pixels). The photo is
//     decoded by jpeg-js, percept decodes it with libjpeg, so the pixels may differ a little.
'use strict';
const fs = require('fs');
const path = require('path');
const jpeg = require('jpeg-js');
const { faceapi, tf, weightMap, synthetic } = require('./face-api-common.js');

async function main() {
  const [dir, out, ...photos] = process.argv.slice(2);
  if (!out) {
    console.error('usage: node face-detector.js FACE_API_MODEL_DIR OUT.json PHOTO.jpg...');
    process.exit(2);
  }
  await tf.setBackend('cpu');
  await faceapi.nets.ssdMobilenetv1.loadFromWeightMap(weightMap(dir, 'ssd_mobilenetv1_model'));
  const net = faceapi.nets.ssdMobilenetv1;
  const { boxes, scores } = await net.forward(synthetic(211, 157));
  const b = boxes[0].arraySync(), s = scores[0].arraySync();
  const anchors = [];
  for (let i = 0; i < s.length; i += 7) anchors.push({ index: i, score: s[i], box: b[i] });
  const result = {
    tool: 'tools/tfjs-reference/face-detector.js',
    library: '@vladmandic/face-api 1.7.15, @tensorflow/tfjs 4.22.0 (cpu backend)',
    synthetic: { width: 211, height: 157, anchors, max_score: Math.max(...s) },
    photos: [],
  };
  for (const photo of photos) {
    const img = jpeg.decode(fs.readFileSync(photo), { useTArray: true, formatAsRGBA: false });
    const t = tf.tensor3d(img.data, [img.height, img.width, 3], 'int32');
    const found = await net.locateFaces(t, { minConfidence: 0.5 });
    result.photos.push({
      photo: path.basename(photo),
      faces: found.map((f) => ({ box: [f.box.x, f.box.y, f.box.width, f.box.height], score: f.score })),
    });
    t.dispose();
  }
  fs.writeFileSync(out, JSON.stringify(result, null, 1) + '\n');
  console.log(`wrote ${out}: ${anchors.length} anchors of the synthetic input, ${photos.length} photos`);
}

main().catch((e) => { console.error(e); process.exit(1); });
