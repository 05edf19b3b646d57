// node validate_compare.mjs INPUT OUTPUT — the Khronos glTF validator on an input document and
// on our enriched output of it (issue 21): exit 1 when the output has an error, or a warning
// whose code the input does not already have. Prints both reports' issues.
import fs from 'node:fs';
import path from 'node:path';
import validator from 'gltf-validator';

async function report(file) {
  const bytes = new Uint8Array(fs.readFileSync(file));
  const dir = path.dirname(file);
  return validator.validateBytes(bytes, {
    maxIssues: 200,
    uri: path.basename(file),
    externalResourceFunction: (uri) =>
      Promise.resolve(new Uint8Array(fs.readFileSync(path.join(dir, decodeURIComponent(uri))))),
  });
}

const [input, output] = process.argv.slice(2);
const a = await report(input), b = await report(output);
const inputWarnings = new Set(a.issues.messages.filter((m) => m.severity === 1).map((m) => m.code));
let bad = 0;
for (const m of b.issues.messages) {
  const isNew = m.severity === 0 || (m.severity === 1 && !inputWarnings.has(m.code));
  if (m.severity <= 1) console.log(`${isNew ? 'NEW ' : ''}${m.severity === 0 ? 'error' : 'warning'} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
  if (isNew) bad++;
}
console.log(`${input}: ${a.issues.numErrors} errors, ${a.issues.numWarnings} warnings; ` +
            `${output}: ${b.issues.numErrors} errors, ${b.issues.numWarnings} warnings, ${bad} new`);
process.exit(bad === 0 ? 0 : 1);
