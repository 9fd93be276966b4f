// Headless Chromium through playwright-core, for `softpath figures` and tests/browser: Debian's
// /usr/bin/chromium (executablePath; playwright never downloads a browser here), WebGL2 in
// software (SwiftShader), no background connections (a closed network refuses them and they slow
// the start). playwright gives each launch a new, empty --user-data-dir.
const { chromium } = require('playwright-core');

const FLAGS = [
  '--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
];

async function launch(executablePath) {
  return chromium.launch({ executablePath, headless: true, args: FLAGS });
}

// Messages that are not errors of the page: SwiftShader's note on reading pixels back.
function harmless(text) {
  return /GPU stall due to ReadPixels/.test(text);
}

module.exports = { launch, harmless, FLAGS };
