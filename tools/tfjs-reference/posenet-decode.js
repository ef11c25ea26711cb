#!/usr/bin/env node
// The PoseNet decoder fixture: TF.js runs the PoseNet graph on a real photo (pure-JS CPU
// backend), and @tensorflow-models/posenet's own decodeMultiplePoses decodes its heads. The
// heads are written beside the poses so that percept's decoder (pose::DecodePoseNet) can be
// checked on exactly the same numbers (tests/pose/PoseNetTfjsTest.cpp).
//
//   node posenet-decode.js MODEL_JSON PHOTO.jpg SIZE OUT_PREFIX
//
// writes OUT_PREFIX.bin (float32 little-endian, NHWC, batch 1: heatmap logits, offsets,
// forward and backward displacements, in that order) and OUT_PREFIX.json (shapes, the
// decoder's settings and the poses in network-input pixels). The photo is letterboxed into
// the SIZE x SIZE input as percept does (scaled to fit, centred, black padding) and scaled to
// [-1, 1]; the resampling is TF.js's bilinear, so the heads are real but not bit-identical to
// what percept's own forward pass gives.
'use strict';
const fs = require('fs');
const path = require('path');
const tf = require('@tensorflow/tfjs');
const posenet = require('@tensorflow-models/posenet');
const jpeg = require('jpeg-js');
const { loadModel } = require('./load-model');

// percept's PoseNetConfig defaults, which are TF.js PoseNet's.
const kStride = 16;
const kMaxPoses = 10;
const kPartScoreThreshold = 0.5;
const kNmsRadius = 20;

function headName(outputs, kind) {
  const name = outputs.find((n) => n.includes(kind));
  if (!name) throw new Error(`the model has no '${kind}' output (outputs: ${outputs.join(', ')})`);
  return name;
}

async function main() {
  const [modelJson, photo, sizeArg, outPrefix] = process.argv.slice(2);
  if (!outPrefix) {
    console.error('usage: node posenet-decode.js MODEL_JSON PHOTO.jpg SIZE OUT_PREFIX');
    process.exit(2);
  }
  const size = parseInt(sizeArg, 10);
  if (!(size > 32 && (size - 1) % kStride === 0)) throw new Error(`SIZE must be 16k + 1, got ${sizeArg}`);
  await tf.setBackend('cpu');
  const { m } = await loadModel(modelJson);
  const img = jpeg.decode(fs.readFileSync(photo), { useTArray: true, formatAsRGBA: false });

  const scale = size / Math.max(img.width, img.height);
  const w = Math.min(size, Math.max(1, Math.round(img.width * scale)));
  const h = Math.min(size, Math.max(1, Math.round(img.height * scale)));
  const padX = Math.floor(0.5 * (size - img.width * scale));
  const padY = Math.floor(0.5 * (size - img.height * scale));
  const input = tf.tidy(() => {
    const rgb = tf.tensor3d(img.data, [img.height, img.width, 3], 'int32').toFloat();
    const resized = tf.image.resizeBilinear(rgb, [h, w]).div(127.5).sub(1);
    // Black (0 in [0, 255]) is -1 after the scaling.
    return resized.add(1).pad([[padY, size - h - padY], [padX, size - w - padX], [0, 0]]).sub(1).expandDims(0);
  });

  const outputs = m.outputNodes;
  const names = ['heatmap', 'offset', 'displacement_fwd', 'displacement_bwd'].map((k) => headName(outputs, k));
  const heads = m.execute(input, names);
  const scores = tf.sigmoid(heads[0]);
  const buffers = await Promise.all([scores, ...heads.slice(1)].map((t) => t.squeeze([0]).buffer()));
  const poses = posenet.decodeMultiplePoses(buffers[0], buffers[1], buffers[2], buffers[3], kStride, kMaxPoses,
                                            kPartScoreThreshold, kNmsRadius);

  fs.writeFileSync(`${outPrefix}.bin`, Buffer.concat(heads.map((t) => Buffer.from(t.dataSync().buffer))));
  const result = {
    made_by: 'tools/tfjs-reference/posenet-decode.js',
    tfjs: tf.version.tfjs,
    posenet: posenet.version,
    model: path.basename(modelJson),
    photo: path.basename(photo),
    input_size: size,
    heads: path.basename(`${outPrefix}.bin`),
    shapes: heads.map((t) => t.shape),
    output_stride: kStride,
    max_poses: kMaxPoses,
    part_score_threshold: kPartScoreThreshold,
    nms_radius: kNmsRadius,
    poses: poses.map((p) => ({
      score: p.score,
      keypoints: p.keypoints.map((k) => [k.position.x, k.position.y, k.score]),
    })),
  };
  fs.writeFileSync(`${outPrefix}.json`, JSON.stringify(result, null, 1));
  console.log(`wrote ${outPrefix}.{bin,json}: ${poses.length} poses, heads ${result.shapes.map((s) => s.join('x')).join(' ')}`);
}

main().catch((e) => { console.error(e.message || e); process.exit(1); });
