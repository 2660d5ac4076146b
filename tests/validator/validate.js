#!/usr/bin/env node
// Runs the Khronos glTF-Validator on one .gltf or .glb file (external buffers and images are read
// beside it) and prints its report summary as one JSON object:
//   {"file", "numErrors", "numWarnings", "numInfos", "numHints", "truncated",
//    "errors": [{"code", "message", "pointer"}], "warnings": [{"code", "message", "pointer"}]}
// Exit code 0 when the validator ran (whatever it found), 2 on bad usage or a file that cannot be read.
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

const file = process.argv[2];
if (!file || process.argv.length > 3) {
  process.stderr.write('usage: validate.js FILE.gltf|FILE.glb\n');
  process.exit(2);
}

let bytes;
try {
  bytes = new Uint8Array(fs.readFileSync(file));
} catch (e) {
  process.stderr.write(`${file}: ${e.message}\n`);
  process.exit(2);
}

const dir = path.dirname(file);
const issue = (m) => ({ code: m.code, message: m.message, pointer: m.pointer || '' });

validator
  .validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 100000,
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        fs.readFile(path.join(dir, decodeURIComponent(uri)), (err, data) => {
          if (err) reject(err.toString());
          else resolve(new Uint8Array(data));
        });
      }),
  })
  .then((report) => {
    const messages = report.issues.messages || [];
    process.stdout.write(
      JSON.stringify({
        file,
        numErrors: report.issues.numErrors,
        numWarnings: report.issues.numWarnings,
        numInfos: report.issues.numInfos,
        numHints: report.issues.numHints,
        truncated: !!report.issues.truncated,
        errors: messages.filter((m) => m.severity === 0).map(issue),
        warnings: messages.filter((m) => m.severity === 1).map(issue),
      }) + '\n'
    );
  })
  .catch((e) => {
    process.stderr.write(`${file}: validator failed: ${e}\n`);
    process.exit(2);
  });
