#!/usr/bin/env node
// Writes a small TF.js graph model (model.json + model.bin) that uses every op percept's
// importer supports, with deterministic weights, for the importer's op-coverage test:
//   node make-ops-model.js OUT_DIR
'use strict';
const fs = require('fs');
const path = require('path');

const out = process.argv[2];
if (!out) { console.error('usage: node make-ops-model.js OUT_DIR'); process.exit(2); }
fs.mkdirSync(out, { recursive: true });

let seed = 7;
function rnd() { seed = (Math.imul(seed, 1664525) + 1013904223) >>> 0; return seed / 4294967296 - 0.5; }
const weights = [];
const chunks = [];
const nodes = [];
function b64(s) { return Buffer.from(s).toString('base64'); }
function constant(name, shape, values, dtype = 'float32') {
  const n = shape.reduce((a, b) => a * b, 1);
  const v = values || Array.from({ length: n }, () => rnd());
  const arr = dtype === 'int32' ? Int32Array.from(v) : Float32Array.from(v);
  chunks.push(Buffer.from(arr.buffer));
  weights.push({ name, shape, dtype });
  nodes.push({ name, op: 'Const', attr: { dtype: { type: dtype === 'int32' ? 'DT_INT32' : 'DT_FLOAT' }, value: { tensor: { dtype: dtype === 'int32' ? 'DT_INT32' : 'DT_FLOAT', tensorShape: { dim: shape.map((s) => ({ size: String(s) })) } } } } });
  return name;
}
const T = { T: { type: 'DT_FLOAT' } };
function ints(l) { return { list: { i: l.map(String) } }; }
function node(name, op, input, attr = {}) { nodes.push({ name, op, input, attr: { ...T, ...attr } }); return name; }
function conv(name, x, k, cin, cout, stride, pad, fused) {
  const w = constant(name + '/w', [k, k, cin, cout]);
  const inputs = [x, w];
  if (fused.includes('BiasAdd')) inputs.push(constant(name + '/b', [cout]));
  if (fused.includes('Prelu')) inputs.push(constant(name + '/alpha', [cout]));
  return node(name, fused.length ? '_FusedConv2D' : 'Conv2D', inputs, {
    strides: ints([1, stride, stride, 1]), padding: { s: b64(pad) }, data_format: { s: b64('NHWC') },
    dilations: ints([1, 1, 1, 1]), ...(fused.length ? { fused_ops: { list: { s: fused.map(b64) } }, num_args: { i: String(fused.length > 1 && fused[1] === 'Prelu' ? 2 : 1) } } : {}),
  });
}
function dw(name, x, k, c, stride, pad, fused) {
  const w = constant(name + '/w', [k, k, c, 1]);
  const inputs = [x, w];
  if (fused.includes('BiasAdd')) inputs.push(constant(name + '/b', [c]));
  return node(name, fused.length ? 'FusedDepthwiseConv2dNative' : 'DepthwiseConv2dNative', inputs, {
    strides: ints([1, stride, stride, 1]), padding: { s: b64(pad) }, data_format: { s: b64('NHWC') },
    dilations: ints([1, 1, 1, 1]), ...(fused.length ? { fused_ops: { list: { s: fused.map(b64) } }, num_args: { i: '1' } } : {}),
  });
}

nodes.push({ name: 'input', op: 'Placeholder', attr: { dtype: { type: 'DT_FLOAT' }, shape: { shape: { dim: [1, 21, 19, 3].map((s) => ({ size: String(s) })) } } } });
const c1 = conv('c1', 'input', 3, 3, 8, 2, 'SAME', ['BiasAdd', 'Relu6']);         // 11x10x8
const c2 = conv('c2', c1, 3, 8, 8, 1, 'VALID', []);                                 // 9x8x8
const ba = node('bias', 'BiasAdd', [c2, constant('bias/b', [8])], { data_format: { s: b64('NHWC') } });
const re = node('relu', 'Relu', [ba]);
const d1 = dw('d1', re, 3, 8, 2, 'SAME', ['BiasAdd', 'Relu']);                    // 5x4x8
const d2 = dw('d2', re, 3, 8, 1, 'SAME', []);                                       // 9x8x8
const mp = node('maxpool', 'MaxPool', [d2], { ksize: ints([1, 2, 2, 1]), strides: ints([1, 2, 2, 1]), padding: { s: b64('SAME') }, data_format: { s: b64('NHWC') } }); // 5x4x8
const ap = node('avgpool', 'AvgPool', [d2], { ksize: ints([1, 3, 3, 1]), strides: ints([1, 2, 2, 1]), padding: { s: b64('SAME') }, data_format: { s: b64('NHWC') } }); // 5x4x8
const add = node('add', 'AddV2', [d1, mp]);
const sub = node('sub', 'Sub', [add, ap]);
const mul = node('mul', 'Mul', [sub, constant('mul/k', [], [0.75])]);
const addc = node('addc', 'Add', [mul, constant('addc/k', [8])]);
const mulc = node('mulc', 'Mul', [addc, constant('mulc/k', [1, 1, 1, 8])]);
const mx = node('max', 'Maximum', [mulc, ap]);
const pr = conv('c3', mx, 1, 8, 6, 1, 'SAME', ['BiasAdd', 'Prelu']);              // 5x4x6
const lr = node('leaky', 'LeakyRelu', [pr], { alpha: { f: 0.1 } });
const el = node('elu', 'Elu', [lr]);
const th = node('tanh', 'Tanh', [el]);
const sg = node('sigmoid', 'Sigmoid', [pr]);
const cat = node('concat', 'ConcatV2', [th, sg, constant('concat/axis', [], [3], 'int32')], { N: { i: '2' }, Tidx: { type: 'DT_INT32' } });
const rs = node('resize', 'ResizeBilinear', [cat, constant('resize/size', [2], [9, 7], 'int32')], { align_corners: { b: false }, half_pixel_centers: { b: true } });
node('resize_nn', 'ResizeNearestNeighbor', [cat, constant('resize_nn/size', [2], [10, 8], 'int32')], { align_corners: { b: false }, half_pixel_centers: { b: false } });
conv('head', rs, 1, 12, 4, 1, 'VALID', ['BiasAdd']);

const model = {
  format: 'graph-model', generatedBy: 'percept tools/tfjs-reference/make-ops-model.js', convertedBy: 'hand-written',
  modelTopology: { node: nodes, library: {}, versions: {} },
  weightsManifest: [{ paths: ['model.bin'], weights }],
};
fs.writeFileSync(path.join(out, 'model.json'), JSON.stringify(model, null, 1));
fs.writeFileSync(path.join(out, 'model.bin'), Buffer.concat(chunks));
console.log(`wrote ${out}/model.json (${nodes.length} nodes) and model.bin`);
