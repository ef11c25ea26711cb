#!/usr/bin/env node
// Reference runs of TF.js graph models on the pure-JS CPU backend of @tensorflow/tfjs, used to
// make and check percept's nn test fixtures and to time the reference in the pose benchmark.
//
//   node reference.js fixture MODEL_JSON OUT_JSON [H W C [NODE...]]   per-node samples on the synthetic
//                                                   input (every node, or the nodes named)
//   node reference.js run MODEL_JSON INPUT_BIN H W C OUT_DIR NAME...   raw float32 NHWC in/out
//   node reference.js time MODEL_JSON RUNS                  median forward time, synthetic input
//
// The synthetic input is defined by integer arithmetic so that C++ builds the same floats
// (tests/nn/TfjsFixture.hpp: SyntheticInput); a model whose input is int32 (MoveNet) gets the
// integers 0..255 themselves (SyntheticImageInput), and `run` rounds its input to int32.
'use strict';
const fs = require('fs');
const path = require('path');
const tf = require('@tensorflow/tfjs');
const { loadModel } = require('./load-model');

function inputShape(model) {
  const ph = model.modelTopology.node.find((n) => n.op === 'Placeholder');
  return ph.attr.shape.shape.dim.map((d) => parseInt(d.size, 10));
}

function intInput(model) {
  const ph = model.modelTopology.node.find((n) => n.op === 'Placeholder');
  return ph.attr.dtype && ph.attr.dtype.type === 'DT_INT32';
}

// Must match SyntheticInput() and SyntheticImageInput() in tests/nn/TfjsFixture.hpp.
function syntheticInput(h, w, c, asInt = false) {
  const data = asInt ? new Int32Array(h * w * c) : new Float32Array(h * w * c);
  let i = 0;
  for (let y = 0; y < h; ++y) for (let x = 0; x < w; ++x) for (let k = 0; k < c; ++k) {
    const v = (x * x * 3 + y * y * 5 + x * y * 7 + k * 61 + ((x >> 4) ^ (y >> 3)) * 37) % 256;
    data[i++] = asInt ? v : v / 127.5 - 1;
  }
  return tf.tensor4d(data, [1, h, w, c], asInt ? 'int32' : 'float32');
}

// Deterministic sample positions (LCG), the same in C++.
function sampleIndices(size, count) {
  const out = [];
  let s = 12345 >>> 0;
  for (let i = 0; i < Math.min(count, size); ++i) {
    s = (Math.imul(s, 1103515245) + 12345) >>> 0;
    out.push(s % size);
  }
  return out;
}

async function fixture(modelJson, outJson, dims) {
  await tf.setBackend('cpu');
  const { m, model } = await loadModel(modelJson);
  let shape = inputShape(model);
  if (dims.length >= 3) shape = [1, ...dims.slice(0, 3).map(Number)];
  const x = syntheticInput(shape[1], shape[2], shape[3], intInput(model));
  const named = dims.slice(3);
  const nodes = named.length ? named
    : model.modelTopology.node.filter((n) => n.op !== 'Const' && n.op !== 'Placeholder').map((n) => n.name);
  const outs = m.execute(x, nodes);
  const result = { model: path.basename(modelJson), tfjs: tf.version.tfjs, backend: tf.getBackend(), input: shape, nodes: [] };
  for (let i = 0; i < nodes.length; ++i) {
    const t = outs[i];
    const v = t.dataSync();
    let sum = 0; let maxAbs = 0;
    for (const a of v) { sum += a; maxAbs = Math.max(maxAbs, Math.abs(a)); }
    const idx = v.length <= 1024 ? Array.from(v.keys()) : sampleIndices(v.length, 256);  // small tensors whole
    result.nodes.push({ name: nodes[i], shape: t.shape, sum, max_abs: maxAbs, samples: idx.map((k) => [k, v[k]]) });
  }
  fs.writeFileSync(outJson, JSON.stringify(result));
  console.log(`wrote ${outJson}: ${nodes.length} nodes, input ${shape.join('x')}`);
}

async function run(modelJson, inputBin, h, w, c, outDir, names) {
  await tf.setBackend('cpu');
  const { m } = await loadModel(modelJson);
  const buf = fs.readFileSync(inputBin);
  const data = new Float32Array(buf.buffer, buf.byteOffset, buf.byteLength / 4);
  const { model } = await loadModel(modelJson);
  const x = intInput(model) ? tf.tensor4d(Int32Array.from(data, (v) => Math.round(v)), [1, h, w, c], 'int32')
    : tf.tensor4d(data, [1, h, w, c]);
  const outs = m.execute(x, names);
  fs.mkdirSync(outDir, { recursive: true });
  (Array.isArray(outs) ? outs : [outs]).forEach((t, i) => {
    const file = path.join(outDir, names[i].replace(/[/:]/g, '_') + '.bin');
    fs.writeFileSync(file, Buffer.from(t.dataSync().buffer));
    console.log(`${names[i]} ${t.shape.join('x')} -> ${file}`);
  });
}

async function time(modelJson, runs) {
  await tf.setBackend('cpu');
  const { m, model } = await loadModel(modelJson);
  const shape = inputShape(model);
  if (shape[1] < 0 || shape[2] < 0) shape[1] = shape[2] = 256;  // a free input size: 256x256
  const x = syntheticInput(shape[1], shape[2], shape[3], intInput(model));
  const times = [];
  for (let i = 0; i < runs; ++i) {
    const t0 = process.hrtime.bigint();
    const outs = m.execute(x);
    (Array.isArray(outs) ? outs : [outs]).forEach((t) => t.dataSync());
    times.push(Number(process.hrtime.bigint() - t0) / 1e6);
  }
  times.sort((a, b) => a - b);
  console.log(JSON.stringify({ tfjs: tf.version.tfjs, backend: tf.getBackend(), runs, median_ms: times[Math.floor(times.length / 2)], min_ms: times[0] }));
}

const [cmd, ...args] = process.argv.slice(2);
const jobs = {
  fixture: () => fixture(args[0], args[1], args.slice(2)),
  run: () => run(args[0], args[1], +args[2], +args[3], +args[4], args[5], args.slice(6)),
  time: () => time(args[0], +(args[1] || 5)),
};
if (!jobs[cmd]) {
  console.error('usage: node reference.js fixture|run|time ... (see the top of this file)');
  process.exit(2);
}
jobs[cmd]().catch((e) => { console.error(e.message || e); process.exit(1); });
