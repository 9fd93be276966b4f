// `softpath figures` (experiments/Viewer.cpp runs it): opens viewer.html in headless Chromium
// through playwright-core (Debian's /usr/bin/chromium, never a downloaded browser) and writes
//   OUT/frame_<step>.png  the robot at each chosen frame,
//   OUT/sequence.png      the robot at all of them at once, along its path.
// Usage: node figures.cjs --html FILE --out DIR --frames i,j,... --steps s,t,... --size WxH --chromium PATH
const fs = require('node:fs');
const path = require('node:path');
const { pathToFileURL } = require('node:url');

function args(argv) {
  const a = {};
  for (let i = 2; i < argv.length; i += 2) {
    if (!argv[i].startsWith('--') || i + 1 >= argv.length) throw new Error('bad argument ' + argv[i]);
    a[argv[i].slice(2)] = argv[i + 1];
  }
  for (const k of ['html', 'out', 'frames', 'steps', 'size', 'chromium'])
    if (!(k in a)) throw new Error('missing --' + k);
  return a;
}

async function main() {
  const a = args(process.argv);
  const { launch, harmless } = require('./chromium.cjs');
  const frames = a.frames.split(',').map(Number);
  const steps = a.steps.split(',').map(Number);
  const [width, height] = a.size.split('x').map(Number);
  const browser = await launch(a.chromium);
  const context = await browser.newContext({ viewport: { width, height }, deviceScaleFactor: 1 });
  const errors = [];
  try {
    const page = await context.newPage();
    page.on('pageerror', (e) => errors.push(String(e)));
    page.on('console', (m) => m.type() === 'error' && !harmless(m.text()) && errors.push(m.text()));
    await page.goto(pathToFileURL(a.html).href);
    await page.waitForFunction(() => window.softpath && (window.softpath.ready || window.softpath.error), null, { timeout: 30000 });
    const err = await page.evaluate(() => window.softpath.error);
    if (err) throw new Error('the viewer failed: ' + err);
    await page.evaluate(() => window.softpath.setFigureMode(true));
    const written = [];
    for (let k = 0; k < frames.length; ++k) {
      await page.evaluate((i) => { window.softpath.setGhosts([]); window.softpath.setFrame(i); }, frames[k]);
      const file = path.join(a.out, `frame_${String(steps[k]).padStart(6, '0')}.png`);
      await page.screenshot({ path: file });
      written.push(file);
    }
    // The sequence: the robot at every chosen frame, the paths shown, the last frame live.
    await page.evaluate((fs_) => {
      window.softpath.setFrame(fs_[fs_.length - 1]);
      window.softpath.setGhosts(fs_.slice(0, -1));
    }, frames);
    const seq = path.join(a.out, 'sequence.png');
    await page.screenshot({ path: seq });
    written.push(seq);
    if (errors.length) throw new Error('console errors in the viewer:\n' + errors.join('\n'));
    for (const f of written) console.log('wrote ' + f);
  } finally {
    await browser.close();
  }
}

main().catch((e) => {
  console.error('softpath figures: ' + (e && e.message ? e.message : e));
  process.exit(1);
});
