// node validate.mjs FILE.glb — the Khronos glTF validator; exit 1 unless 0 errors and
// 0 warnings (tests/bake, issue 8). Prints the issues it found.
import fs from 'node:fs';
import validator from 'gltf-validator';

const file = process.argv[2];
const bytes = new Uint8Array(fs.readFileSync(file));
const report = await validator.validateBytes(bytes, { maxIssues: 100 });
const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
for (const m of messages) console.log(`${m.severity} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
console.log(`${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos, ${numHints} hints`);
process.exit(numErrors === 0 && numWarnings === 0 ? 0 : 1);
