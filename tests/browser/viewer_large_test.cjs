// The viewer of a long run (ctest label browser, run alone): 20 000 steps of Ball in Cup with a
// frame every 10 steps (the path gain lowered so that the goal is never reached, the stall time
// raised so that the slow robot is not taken for a stuck one). viewer.html must stay under 20 MB,
// and its time to ready in headless Chromium must stay within MAX_LOAD_RATIO of a 200-step run's
// viewer, loaded in the same browser, the two taking turns (A B A B ...), the best of three each:
// a ratio in one run, so that a busy machine slows both alike (docs/viewer.md has the times).
// Usage: NODE_PATH=BUILD/viewer/node_modules node viewer_large_test.cjs --softpath BIN
//   --config experiments/ball_in_cup.yaml --viewer-src viewer --chromium /usr/bin/chromium
const fs = require('node:fs');
const os = require('node:os');
const path = require('node:path');
const { spawnSync } = require('node:child_process');
const { pathToFileURL } = require('node:url');

const { options, check, run: runTest } = require('./harness.cjs');

const opt = options();
const { launch, harmless } = require(path.resolve(opt['viewer-src'], 'chromium.cjs'));
const MAX_BYTES = 20 * 1024 * 1024;
// 100 times the frames; the page's fixed cost (Chromium, three.js, the scene) is most of the
// small viewer's time, so a viewer whose decoding or drawing grew with the frame count fails.
const MAX_LOAD_RATIO = 4;

async function main() {
  const tStart = Date.now();
  const work = fs.mkdtempSync(path.join(os.tmpdir(), 'softpath-browser-large-'));
  const out = path.join(work, 'run');
  try {
    const run = spawnSync(opt.softpath, ['run', opt.config, '--out', out, '--quiet', '--set', 'simulation.max_steps=20000',
      '--set', 'simulation.path_gain=0.01', '--set', 'simulation.stall_time=1000', '--set', 'output.frames_every=10'], { encoding: 'utf8', timeout: 240000 });
    check(run.status === 0 || run.status === 1, 'the 20 000-step run completes', run.stdout + run.stderr);
    const smallOut = path.join(work, 'small');
    const small = spawnSync(opt.softpath, ['run', opt.config, '--out', smallOut, '--quiet', '--set', 'simulation.max_steps=200',
      '--set', 'simulation.path_gain=0.01', '--set', 'output.frames_every=10'], { encoding: 'utf8', timeout: 240000 });
    check(small.status === 0 || small.status === 1, 'the 200-step baseline run completes', small.stdout + small.stderr);
    const smallView = spawnSync(opt.softpath, ['view', smallOut], { encoding: 'utf8', timeout: 60000 });
    check(smallView.status === 0, 'the baseline viewer is written', smallView.stderr);
    const result = JSON.parse(fs.readFileSync(path.join(out, 'result.json'), 'utf8'));
    check(result.timing.steps === 20000, `it ran ${result.timing.steps} steps`);
    const frames = fs.readdirSync(path.join(out, 'frames')).filter((f) => /^frame_\d+\.obj$/.test(f)).length;
    const t = Date.now();
    const view = spawnSync(opt.softpath, ['view', out], { encoding: 'utf8', timeout: 60000 });
    const viewMs = Date.now() - t;
    check(view.status === 0, `softpath view took ${viewMs} ms`, view.stderr);
    const html = path.join(out, 'viewer.html');
    const bytes = fs.statSync(html).size;
    check(bytes < MAX_BYTES, `viewer.html of ${frames} frames x ${result.robot_nodes} nodes is ${(bytes / 1e6).toFixed(2)} MB (< 20 MiB)`);

    // Three loads of each, taking turns, each in a new browser context (its own renderer process,
    // empty cache): the best is the page's cost, the others say how much other work added.
    const browser = await launch(opt.chromium);
    const errors = [];
    try {
      const loads = { large: [], small: [] };
      let page = null;
      for (let k = 0; k < 6; ++k) {
        const which = k % 2 === 0 ? 'large' : 'small';
        const file = which === 'large' ? html : path.join(smallOut, 'viewer.html');
        if (page) await page.context().close();
        page = await (await browser.newContext({ viewport: { width: 1280, height: 800 } })).newPage();
        page.on('pageerror', (e) => errors.push(String(e)));
        page.on('console', (m) => m.type() === 'error' && !harmless(m.text()) && errors.push(m.text()));
        const t0 = Date.now();
        await page.goto(pathToFileURL(file).href, { timeout: 60000 });
        await page.waitForFunction(() => window.softpath && (window.softpath.ready || window.softpath.error), null, { polling: 10, timeout: 60000 });
        const wall = Date.now() - t0;
        const s = await page.evaluate(() => ({ ready: window.softpath.ready, error: window.softpath.error, frames: window.softpath.frameCount, timings: window.softpath.timings }));
        if (!s.ready) throw new Error(`the ${which} viewer failed: ` + s.error);
        loads[which].push({ wall, ...s });
      }
      // The last page open is the small one: open the large one again for the frame changes.
      await page.context().close();
      page = await (await browser.newContext({ viewport: { width: 1280, height: 800 } })).newPage();
      page.on('pageerror', (e) => errors.push(String(e)));
      await page.goto(pathToFileURL(html).href, { timeout: 60000 });
      await page.waitForFunction(() => window.softpath && (window.softpath.ready || window.softpath.error), null, { polling: 10, timeout: 60000 });
      const bestOf = (list) => list.reduce((a, b) => (b.wall < a.wall ? b : a));
      const best = bestOf(loads.large);
      const base = bestOf(loads.small);
      check(loads.large.every((l) => l.frames === frames), `the viewer shows all ${frames} frames`);
      const ratio = best.wall / Math.max(1, base.wall);
      check(ratio < MAX_LOAD_RATIO, `ready ${best.wall} ms after navigating, ${ratio.toFixed(2)} x the ${base.frames}-frame viewer's ${base.wall} ms (< ${MAX_LOAD_RATIO} x; best of ${loads.large.map((l) => l.wall).join(', ')} and ${loads.small.map((l) => l.wall).join(', ')} ms; script start ${best.timings.start.toFixed(0)} ms, data decoded ${best.timings.decoded.toFixed(0)} ms, first frame drawn ${best.timings.ready.toFixed(0)} ms, page clock)`);
      const t1 = Date.now();
      await page.evaluate((n) => { for (let i = 0; i < n; i += Math.max(1, Math.floor(n / 100))) window.softpath.setFrame(i); }, frames);
      check(true, `100 frame changes in ${Date.now() - t1} ms`);
      check(errors.length === 0, 'no console errors', errors.join('\n'));
    } finally {
      await browser.close();
    }
  } finally {
    fs.rmSync(work, { recursive: true, force: true });
  }
  console.log(`large viewer test: ${((Date.now() - tStart) / 1000).toFixed(1)} s`);
}

runTest(main);
