// What the browser tests share: their `--name value` options, TAP-like checks, and the ending
// that prints the tally and sets the exit code (1 if any check failed or main threw).
function options() {
  const opt = {};
  for (let i = 2; i + 1 < process.argv.length; i += 2) opt[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
  return opt;
}

let passed = 0;
let failed = 0;
function check(cond, what, detail = '') {
  if (cond) {
    passed++;
    console.log('ok - ' + what);
  } else {
    failed++;
    console.log('FAIL - ' + what + (detail ? ': ' + detail : ''));
  }
  return cond;
}

function run(main) {
  main()
    .catch((e) => {
      failed++;
      console.log('FAIL - ' + (e && e.stack ? e.stack : e));
    })
    .finally(() => {
      console.log(`${passed} passed, ${failed} failed`);
      process.exitCode = failed ? 1 : 0;
    });
}

module.exports = { options, check, run };
