// Runs the Khronos glTF-Validator on each file given; one line per file, then the first errors.
// Exits 1 when any file has an error (or cannot be read), 2 on bad usage, 3 when the validator
// is not installed (run tests/tools/gltf/install.sh).
//
//   node tests/tools/gltf/validate.mjs FILE.glb [FILE.gltf ...]
let validateFile, VALIDATOR_VERSION;
try {
  ({ validateFile, VALIDATOR_VERSION } = await import('./validator.mjs'));
} catch (e) {
  console.error(`validate.mjs: gltf-validator is not installed (run tests/tools/gltf/install.sh): ${e.message}`);
  process.exit(3);
}

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node validate.mjs FILE...');
  process.exit(2);
}
const SHOWN = 5;
let failed = 0;
for (const file of files) {
  let r;
  try {
    r = await validateFile(file);
  } catch (e) {
    console.log(`${file}: cannot validate: ${e.message ?? e}`);
    failed++;
    continue;
  }
  console.log(`${file}: ${r.errors} errors, ${r.warnings} warnings, ${r.infos} infos, ${r.hints} hints`);
  const errors = r.messages.filter((m) => m.severity === 0);
  for (const m of errors.slice(0, SHOWN)) console.log(`  error ${m.code} at ${m.pointer ?? m.offset ?? '?'}: ${m.message}`);
  if (errors.length > SHOWN) console.log(`  ... ${errors.length - SHOWN} more errors`);
  if (r.errors > 0) failed++;
}
console.log(`glTF-Validator ${VALIDATOR_VERSION}: ${files.length - failed} of ${files.length} files without errors`);
process.exit(failed ? 1 : 0);
