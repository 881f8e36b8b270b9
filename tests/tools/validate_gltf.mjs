// Runs the Khronos glTF validator on one file and prints a one-line summary.
// Usage: node validate_gltf.mjs <node_modules dir holding gltf-validator> <file.glb>
// Exit status: 0 when there are no errors and no warnings, 1 otherwise, 2 on usage/load errors.
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join } from 'node:path';

const [root, file] = process.argv.slice(2);
if (!root || !file) {
  console.log('usage: node validate_gltf.mjs <node_modules> <file.glb>');
  process.exit(2);
}
let validator;
try {
  validator = createRequire(join(root, 'x.js'))('gltf-validator');
} catch (e) {
  console.log(`cannot load gltf-validator from ${root}: ${e.message}`);
  process.exit(2);
}
try {
  const report = await validator.validateBytes(new Uint8Array(readFileSync(file)), { maxIssues: 50 });
  const n = report.issues;
  console.log(`gltf-validator ${report.validatorVersion}: errors=${n.numErrors} warnings=${n.numWarnings} infos=${n.numInfos} hints=${n.numHints}`);
  for (const m of n.messages) console.log(`  [${m.severity}] ${m.code} ${m.pointer ?? ''}: ${m.message}`);
  process.exit(n.numErrors === 0 && n.numWarnings === 0 ? 0 : 1);
} catch (e) {
  console.log(`validation failed: ${e.message ?? e}`);
  process.exit(2);
}
