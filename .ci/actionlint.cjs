// Run actionlint (its wasm build, npm package `actionlint`) on the workflow files given as
// arguments; print each finding as file:line:col: message [kind] and exit 1 if any.
const { readFileSync } = require("node:fs");
const { createLinter } = require("./node/node_modules/actionlint/node.cjs");

createLinter().then((lint) => {
  let n = 0;
  for (const file of process.argv.slice(2)) {
    for (const r of lint(readFileSync(file, "utf8"), file)) {
      console.error(`${r.file}:${r.line}:${r.column}: ${r.message} [${r.kind}]`);
      n++;
    }
  }
  process.exit(n > 0 ? 1 : 0);
});
