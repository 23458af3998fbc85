// The Khronos glTF-Validator on one file (.glb, or .gltf with its resources beside it).
import fs from 'node:fs';
import path from 'node:path';
import validator from 'gltf-validator';

export const VALIDATOR_VERSION = validator.version();

/** The validator's report on `file`: { errors, warnings, infos, hints, messages }. */
export async function validateFile(file) {
  const dir = path.dirname(path.resolve(file));
  const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
    uri: path.basename(file),
    maxIssues: 0, // no limit
    externalResourceFunction: async (uri) => new Uint8Array(fs.readFileSync(path.join(dir, decodeURIComponent(uri)))),
  });
  const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
  return { errors: numErrors, warnings: numWarnings, infos: numInfos, hints: numHints, messages };
}
