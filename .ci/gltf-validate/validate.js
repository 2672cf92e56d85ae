#!/usr/bin/env node
// Runs the Khronos glTF-Validator (npm package `gltf-validator`) on each file given.
// Prints a one-line verdict per file and exits 1 if any file has an error.
// Usage: node .ci/gltf-validate/validate.js out/window.glb [more.glb ...]
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

async function main(files) {
  if (files.length === 0) {
    console.error('usage: validate.js FILE.glb [FILE.glb ...]');
    process.exit(2);
  }
  let failed = false;
  for (const file of files) {
    const bytes = new Uint8Array(fs.readFileSync(file));
    const report = await validator.validateBytes(bytes, { uri: path.basename(file), maxIssues: 50 });
    const i = report.issues;
    console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ${i.numHints} hints`);
    for (const m of i.messages) {
      if (m.severity === 0 || process.env.GLTF_VALIDATE_VERBOSE) {
        console.log(`  [${m.severity}] ${m.code}: ${m.message} (${m.pointer || ''})`);
      }
    }
    if (i.numErrors > 0) failed = true;
  }
  process.exit(failed ? 1 : 0);
}

main(process.argv.slice(2)).catch((e) => {
  console.error(`validator failed: ${e}`);
  process.exit(1);
});
