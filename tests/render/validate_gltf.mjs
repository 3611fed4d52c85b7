// node validate_gltf.mjs VALIDATOR_DIR FILE.glb... — runs the Khronos glTF validator on each file,
// prints its issue counts and every error, and exits 1 when any file has an error.
import { createRequire } from 'module';
import { readFileSync } from 'fs';
import { resolve } from 'path';

const [validatorDir, ...files] = process.argv.slice(2);
const require = createRequire(resolve(validatorDir) + '/');
let validator;
try {
  validator = require('gltf-validator');
} catch {
  console.log(`gltf-validator is not installed in ${validatorDir}: skipped (scripts/test installs it with npm)`);
  process.exit(77);  // ctest's SKIP_RETURN_CODE
}
let failed = false;
for (const file of files) {
  const report = await validator.validateBytes(new Uint8Array(readFileSync(file)), { maxIssues: 100 });
  const { numErrors, numWarnings, numInfos } = report.issues;
  console.log(`${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos (validator ${report.validatorVersion})`);
  for (const message of report.issues.messages) {
    if (message.severity <= 1) console.log(`  ${message.severity === 0 ? 'error' : 'warning'} ${message.code} ${message.pointer ?? ''}: ${message.message}`);
  }
  if (numErrors > 0) failed = true;
}
process.exit(failed ? 1 : 0);
