'use strict';
// What the face-api reference tools share: the library (its Node build on @tensorflow/tfjs;
// the CPU backend is selected by the tools), its weights read from a bare manifest, and the
// synthetic image percept's tests regenerate exactly.
const fs = require('fs');
const path = require('path');
const faceapi = require('@vladmandic/face-api/dist/face-api.node-wasm.js');

const tf = faceapi.tf;

function weightMap(dir, name) {
  const manifest = JSON.parse(fs.readFileSync(path.join(dir, `${name}-weights_manifest.json`), 'utf8'));
  const maps = {};
  for (const group of manifest) {
    const bytes = Buffer.concat(group.paths.map((p) => fs.readFileSync(path.join(dir, p))));
    Object.assign(maps, tf.io.decodeWeights(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength), group.weights));
  }
  return maps;
}

// v(x, y, c) = (7x + 13y + 50c + 3 ((x y) mod 31)) mod 256, as an int32 H x W x 3 tensor.
function synthetic(width, height) {
  const v = new Int32Array(width * height * 3);
  for (let y = 0; y < height; ++y)
    for (let x = 0; x < width; ++x)
      for (let c = 0; c < 3; ++c) v[(y * width + x) * 3 + c] = (7 * x + 13 * y + 50 * c + 3 * ((x * y) % 31)) % 256;
  return tf.tensor3d(v, [height, width, 3], 'int32');
}

module.exports = { faceapi, tf, weightMap, synthetic };
