// node bundle.js OUT.js: view3d.js with three.js and its OrbitControls as one
// minified classic script (an IIFE, ASCII only, no licence comments: the
// licence goes beside the page), for `thermo report` to inline. Run by the
// build (cmake/ReportAssets.cmake).
'use strict';
const path = require('path');
const esbuild = require('esbuild');

const out = process.argv[2];
if (!out) {
  console.error('usage: node bundle.js OUT.js');
  process.exit(2);
}
esbuild.buildSync({
  entryPoints: [path.join(__dirname, 'view3d.js')],
  bundle: true,
  minify: true,
  format: 'iife',
  charset: 'ascii',
  target: 'es2020',
  legalComments: 'none',
  logLevel: 'warning',
  outfile: out,
});
