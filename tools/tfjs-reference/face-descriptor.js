#!/usr/bin/env node
// The face-descriptor fixture: @vladmandic/face-api's own FaceRecognitionNet (the port of
// dlib's metric ResNet) computes 128-D descriptors in TF.js (pure-JS CPU backend), so that
// percept's OpenCV DNN build of the same network (reid::FaceEmbedder) can be checked against
// the library's output on the same pixels (tests/reid/FaceEmbedderTest.cpp).
//
//   node face-descriptor.js FACE_API_MODEL_DIR OUT.json PHOTO.jpg...
//
// Two kinds of input, both given to computeFaceDescriptor as a tensor (so the library pads to
// a square and resizes to 150 itself):
//   - "synthetic": a 173 x 131 RGB image of integers v(x, y, c) = (7x + 13y + 50c + 3 ((x y) mod 31)) mod 256,
//     which percept regenerates exactly;
//   - every face face-api's SSD MobileNet v1 finds in each photo (score >= 0.5), cropped at its
//     box rounded to whole pixels. The photo is decoded by jpeg-js, percept decodes it with
//     libjpeg, so these pixels may differ by a grey level or so.
'use strict';
const fs = require('fs');
const path = require('path');
const jpeg = require('jpeg-js');
const { faceapi, tf, weightMap, synthetic } = require('./face-api-common.js');

async function descriptor(t) {
  return Array.from(await faceapi.nets.faceRecognitionNet.computeFaceDescriptor(t));
}

async function main() {
  const [dir, out, ...photos] = process.argv.slice(2);
  if (!out) {
    console.error('usage: node face-descriptor.js FACE_API_MODEL_DIR OUT.json PHOTO.jpg...');
    process.exit(2);
  }
  await tf.setBackend('cpu');
  await faceapi.nets.faceRecognitionNet.loadFromWeightMap(weightMap(dir, 'face_recognition_model'));
  await faceapi.nets.ssdMobilenetv1.loadFromWeightMap(weightMap(dir, 'ssd_mobilenetv1_model'));
  const result = {
    tool: 'tools/tfjs-reference/face-descriptor.mjs',
    library: '@vladmandic/face-api 1.7.15, @tensorflow/tfjs 4.22.0 (cpu backend)',
    synthetic: { width: 173, height: 131, descriptor: await descriptor(synthetic(173, 131)) },
    faces: [],
  };
  for (const photo of photos) {
    const img = jpeg.decode(fs.readFileSync(photo), { useTArray: true, formatAsRGBA: false });
    const t = tf.tensor3d(img.data, [img.height, img.width, 3], 'int32');
    const found = await faceapi.detectAllFaces(t, new faceapi.SsdMobilenetv1Options({ minConfidence: 0.5 }));
    for (const f of found) {
      const b = f.box;
      const x = Math.max(0, Math.round(b.x)), y = Math.max(0, Math.round(b.y));
      const w = Math.min(img.width - x, Math.round(b.width)), h = Math.min(img.height - y, Math.round(b.height));
      const crop = tf.slice(t, [y, x, 0], [h, w, 3]);
      result.faces.push({ photo: path.basename(photo), box: [x, y, w, h], score: f.score, descriptor: await descriptor(crop) });
      crop.dispose();
    }
    t.dispose();
  }
  fs.writeFileSync(out, JSON.stringify(result, null, 1) + '\n');
  console.log(`wrote ${out}: the synthetic input and ${result.faces.length} faces`);
}

main().catch((e) => { console.error(e); process.exit(1); });
