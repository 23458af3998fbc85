// Decimates a mesh with independent tools, for coarse test inputs with sharp tips: obj2gltf
// (Cesium) reads the OBJ, glTF-Transform welds it and simplifies it with meshoptimizer's
// simplifier (quadric error, borders locked), and the result is written back as an OBJ.
//
//   node tests/tools/gltf/decimate.mjs IN.obj OUT.obj TARGET_VERTICES [ERROR]
//
// (after tests/tools/gltf/install.sh). ERROR is meshoptimizer's target error relative to the
// mesh's extent (default 0.05). Deterministic: rerunning it writes the same bytes.
import fs from 'node:fs';
import { NodeIO } from '@gltf-transform/core';
import { weld, simplify } from '@gltf-transform/functions';
import { MeshoptSimplifier } from 'meshoptimizer';
import obj2gltf from 'obj2gltf';

const [inPath, outPath, targetArg, errorArg] = process.argv.slice(2);
if (!inPath || !outPath || !targetArg) {
  console.error('usage: decimate.mjs IN.obj OUT.obj TARGET_VERTICES [ERROR]');
  process.exit(2);
}
const target = Number(targetArg);
const error = errorArg ? Number(errorArg) : 0.05;

const io = new NodeIO();
const glb = await obj2gltf(inPath, { binary: true });
const doc = await io.readBinary(new Uint8Array(glb));
await MeshoptSimplifier.ready;
await doc.transform(weld());
const count = () => doc.getRoot().listMeshes()
  .flatMap((m) => m.listPrimitives())
  .reduce((n, p) => n + p.getAttribute('POSITION').getCount(), 0);
const before = count();
await doc.transform(simplify({ simplifier: MeshoptSimplifier, ratio: target / before, error, lockBorder: true }),
  weld());

// One OBJ: every primitive's positions (welded again across primitives by position) and faces.
const index = new Map();
const positions = [];
const faces = [];
for (const mesh of doc.getRoot().listMeshes()) {
  for (const prim of mesh.listPrimitives()) {
    const pos = prim.getAttribute('POSITION');
    const ids = [];
    for (let i = 0; i < pos.getCount(); i++) {
      const p = pos.getElement(i, []);
      const key = p.join(',');
      if (!index.has(key)) {
        index.set(key, positions.length);
        positions.push(p);
      }
      ids.push(index.get(key));
    }
    const idx = prim.getIndices();
    for (let t = 0; t + 2 < idx.getCount(); t += 3) {
      const [a, b, c] = [idx.getScalar(t), idx.getScalar(t + 1), idx.getScalar(t + 2)].map((k) => ids[k]);
      if (a !== b && b !== c && a !== c) faces.push([a, b, c]);
    }
  }
}
let text = `# ${outPath.split('/').pop()}: ${inPath.split('/').pop()} decimated from ${before} to ` +
  `${positions.length} vertices by meshoptimizer (glTF-Transform simplify, error ${error}, borders locked)\n`;
for (const p of positions) text += `v ${p.map((x) => Number(x.toPrecision(9))).join(' ')}\n`;
for (const f of faces) text += `f ${f[0] + 1} ${f[1] + 1} ${f[2] + 1}\n`;
fs.writeFileSync(outPath, text);
console.log(`${inPath}: ${before} -> ${positions.length} vertices, ${faces.length} faces -> ${outPath}`);
