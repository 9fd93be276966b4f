// Bundles src/main.js with three.js into one classic (IIFE) script, so that viewer.html works
// from file:// where ES modules cannot load. Usage: NODE_PATH=BUILD/node_modules node build.cjs OUTFILE
// (node_modules lives in the build directory, not beside the sources).
const path = require('node:path');
const esbuild = require('esbuild');

const outfile = process.argv[2];
if (!outfile) {
  console.error('usage: node build.cjs OUTFILE');
  process.exit(2);
}
const nodePaths = process.env.NODE_PATH ? process.env.NODE_PATH.split(path.delimiter) : [];
esbuild
  .build({
    entryPoints: [path.join(__dirname, 'src', 'main.js')],
    bundle: true,
    format: 'iife',
    platform: 'browser',
    target: ['es2020'],
    minify: true,
    legalComments: 'eof',
    nodePaths,
    outfile,
    logLevel: 'warning',
  })
  .catch(() => process.exit(1));
