'use strict';
// Stand-in for sharp (see package.json): any use of it is a mistake in make_corpus.mjs.
module.exports = function sharp() {
  throw new Error('sharp is stubbed out in tests/tools/gltf: texture processing is not available');
};
