// Test of the web build on the real page: the app starts in headless Chromium, once on
// WebGL2 and once on WebGPU (both on SwiftShader, a software GPU); the opened experiment
// settles, averages and converges to two rolls going down along the walls, drawn inside
// the simulation view (ψ > 0 contours in the half of the box status() says, ψ < 0 in the
// other), and says so in a hidden ARIA live region; α_w = 1 kills the convection; the real
// sliders, dragged with the mouse (α_w, tilt, frequency, N) and on a phone with a finger
// in the drawer (α_w), change the running simulation; it logs no error; and in a browser
// with neither WebGPU nor WebGL2 it says so on the page instead of spinning forever.
//
//   node --test tests/browser/smoke.test.mjs       (scripts/test runs it after trunk build)
//
// Environment:
//   GRAINBOX_DIST        the built site to serve (default: dist/ at the repository root)
//   GRAINBOX_CHROMIUM    the browser (default: /usr/bin/chromium)
//   GRAINBOX_SHOTS       where screenshots go (default: target/browser-test/)
//   GRAINBOX_PICTURE_MS  how long the app may take to converge to its picture (default: 60000)
//   GRAINBOX_ANY_BACKEND =1: don't fail when a run renders with another backend than the
//                        one its flags ask for (WebGPU falling back to WebGL2, say)

import assert from 'node:assert/strict';
import { existsSync, mkdirSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { after, before, describe, test } from 'node:test';
import { fileURLToPath } from 'node:url';

import {
  NO_GRAPHICS_FLAGS,
  WEBGL2_FLAGS,
  WEBGPU_FLAGS,
  assertNotBlank,
  centre,
  colourStats,
  countNear,
  crop,
  decodePng,
  launchChromium,
  loadApp,
  mouseDragSlider,
  openApp,
  serveDir,
  sliderStep,
  touchDragSlider,
  touchSession,
} from './lib.mjs';

const REPO = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
const DIST = resolve(process.env.GRAINBOX_DIST ?? join(REPO, 'dist'));
const SHOTS = resolve(process.env.GRAINBOX_SHOTS ?? join(REPO, 'target', 'browser-test'));
const PICTURE_MS = Number(process.env.GRAINBOX_PICTURE_MS ?? 60_000);

/** Colours of the convection overlay (src/app/flow.rs): ψ > 0 and ψ < 0 contours, arrows. */
const PSI_POS = [255, 170, 60];
const PSI_NEG = [170, 140, 255];
const ARROW = [120, 230, 255];
const ANY_BACKEND = process.env.GRAINBOX_ANY_BACKEND === '1';

/** One browser configuration per run, and the backend wgpu should pick (wgpu's own name,
 *  as `window.grainbox.status().backend` reports it): the same checks on each. */
const RUNS = [
  { name: 'webgl2', flags: WEBGL2_FLAGS, backend: 'gl' },
  { name: 'webgpu', flags: WEBGPU_FLAGS, backend: 'webgpu' },
];

/** The hidden live region and panel summary (src/app/web.rs) with status().announce, read
 *  in one evaluation, once the region has caught up with status() (it is written at the
 *  end of a frame; status() may be read between a change and that frame). */
async function liveRegion(app, timeout = 5_000) {
  const read = () =>
    app.page.evaluate(() => {
      const live = document.getElementById('grainbox-live');
      const summary = document.getElementById('grainbox-summary');
      return {
        text: live?.textContent ?? null,
        role: live?.getAttribute('role') ?? null,
        live: live?.getAttribute('aria-live') ?? null,
        summary: summary?.textContent ?? null,
        // status() is null while a frame holds the session: then read again.
        announce: JSON.parse(window.grainbox.status() ?? '{"announce": null}').announce,
      };
    });
  const end = Date.now() + timeout;
  let r = await read();
  while ((r.announce === null || r.text !== r.announce) && Date.now() < end) {
    await new Promise((done) => setTimeout(done, 100));
    r = await read();
  }
  return r;
}

let server;

before(async () => {
  assert.ok(
    existsSync(join(DIST, 'index.html')),
    `${DIST}/index.html is missing: build it first (trunk build --release)`,
  );
  server = await serveDir(DIST);
  mkdirSync(SHOTS, { recursive: true });
});

after(async () => {
  await server?.close();
});

for (const run of RUNS) {
  describe(`grainbox on ${run.name}`, () => {
    let browser;
    let app;
    let convecting = null; // the converged experiment's intensity, mm/s

    before(async () => {
      browser = await launchChromium(run.flags);
      console.log(`# ${run.name}: ${browser.browserType().name()} ${browser.version()}`);
    });

    after(async () => {
      await browser?.close();
    });

    test('starts: #loading_text removed, no error shown', async () => {
      const started = Date.now();
      app = await openApp(browser, server.url);
      console.log(`# ${run.name}: started in ${Date.now() - started} ms`);
    });

    test(`renders with ${run.backend}`, async (t) => {
      if (!app) return t.skip('the app did not start');
      const graphics = await app.backend();
      console.log(`# ${run.name}: wgpu renders with ${graphics.backend}: ${JSON.stringify(graphics)}`);
      assert.notEqual(graphics.backend, null, 'window.grainbox.status() names the backend wgpu chose');
      if (graphics.backend !== run.backend && ANY_BACKEND) {
        t.diagnostic(`wanted ${run.backend}, got ${graphics.backend} (allowed: GRAINBOX_ANY_BACKEND=1)`);
        return;
      }
      assert.equal(graphics.backend, run.backend, 'the backend wgpu picked');
    });

    test('opens settling, averages, converges to two rolls going down along the walls', async (t) => {
      if (!app) return t.skip('the app did not start');
      const status = await waitForStatus(app, (s) => s.phase === 'converged', PICTURE_MS);
      const phases = status.phases.map((p) => p.phase);
      console.log(
        `# ${run.name}: phases ${JSON.stringify(status.phases)}, picture after ` +
          `${status.time_to_picture.toFixed(2)} s, ${status.sim_time.toFixed(1)} simulated s`,
      );
      assert.deepEqual(phases, ['settling', 'averaging', 'converged'], 'the phases, in order');
      const f = status.fields;
      console.log(`# ${run.name}: convection ${JSON.stringify(f)}`);
      assert.equal(f.cells, 2, 'two rolls');
      assert.equal(f.side_flow_left, 'down', 'down along the left wall');
      assert.equal(f.side_flow_right, 'down', 'down along the right wall');
      assert.ok(f.intensity > 3 * f.intensity_err, `a significant flow: ${f.intensity} ± ${f.intensity_err}`);
      convecting = f.intensity;
    });

    // The canvas says nothing to a screen reader: a hidden live region (src/app/web.rs,
    // announce) says in words what the view shows, the same text as status().announce.
    test('the hidden live region says what the view shows, as status() does', async (t) => {
      if (!app) return t.skip('the app did not start');
      const region = await liveRegion(app);
      console.log(`# ${run.name}: live region ${JSON.stringify(region)}`);
      assert.equal(region.role, 'status');
      assert.equal(region.live, 'polite');
      assert.equal(region.text, region.announce, 'the region follows status().announce');
      assert.match(region.text, /^two convection rolls; the gas sinks along both walls; intensity \d+ ± \d+ mm\/s$/);
      assert.match(region.summary, /scene experiment; running; disks N = 1000;/);
    });

    test('draws the converged picture inside the simulation view', async (t) => {
      if (!app) return t.skip('the app did not start');
      const png = await app.canvasScreenshot();
      const file = join(SHOTS, `${run.name}.png`);
      writeFileSync(file, png);
      const status = await app.status();
      const scale = await app.page.evaluate(() => window.devicePixelRatio);
      const [x0, y0, x1, y1] = status.view.map((v) => v * scale);
      const view = crop(decodePng(png), [x0, y0, x1, y1]);
      const stats = colourStats(view);
      const counts = { psiPos: countNear(view, PSI_POS), psiNeg: countNear(view, PSI_NEG), arrows: countNear(view, ARROW) };
      console.log(`# ${run.name}: ${file}, view ${view.width}×${view.height}: ${JSON.stringify({ ...stats, ...counts })}`);
      assert.ok(view.width > 200 && view.height > 200, `the view is ${view.width}×${view.height} px`);
      // The view's background is one grey; disks, arrows, contours and text are the rest.
      assertNotBlank(stats, { minColours: 20, minOtherPixels: 2000, maxShare: 0.97 });
      assert.ok(counts.psiPos > 200, `the left roll's contours: ${counts.psiPos} px`);
      assert.ok(counts.psiNeg > 200, `the right roll's contours: ${counts.psiNeg} px`);
      assert.ok(counts.arrows > 200, `the velocity arrows: ${counts.arrows} px`);
      rollsWhereStatusSays(decodePng(png), status, scale, run.name);
    });

    // Between elastic walls the mean flow vanishes only slowly: a minute's average keeps
    // 0–12 mm/s of rolls that come and go (a 300 s average: 2.6 ± 3.0 mm/s, against
    // 26–28 mm/s with α_w = 0.7). So: once converged and within PICTURE_MS more of
    // averaging, no significant roll, the picture not called a flow, and the intensity
    // below half the convecting one.
    test('elastic walls kill the convection: no roll, the intensity falls', async (t) => {
      if (!app || convecting === null) return t.skip('no converged experiment to compare with');
      const set = (v) => app.page.evaluate((v) => window.grainbox.set('alpha_w', v), v);
      assert.equal(await set(1), null);
      try {
        const converged = (s) => s.phase === 'converged' && s.params.alpha_w === 1;
        await waitForStatus(app, converged, PICTURE_MS);
        // A roll that comes and goes can outlast the first converged average (a minute's
        // average keeps 0–12 mm/s of them, once 18.6 mm/s was seen): the picture goes on
        // averaging, so wait for it to lose them, as a class watching would. A roll the
        // walls really drive never goes.
        let status;
        try {
          status = await waitForStatus(
            app,
            (s) => converged(s) && s.fields.cells === 0 && s.fields.intensity < 0.5 * convecting,
            PICTURE_MS,
          );
        } catch (e) {
          const last = await app.status();
          throw new Error(
            `rolls stay between elastic walls (convecting ${convecting} mm/s; seed ${last?.seed}, ` +
              `t = ${last?.sim_time} s): ${JSON.stringify(last?.fields)}`,
          );
        }
        const f = status.fields;
        console.log(`# ${run.name}: after alpha_w = 1: phases ${JSON.stringify(status.phases)}, ${JSON.stringify(f)}`);
        assert.deepEqual(status.phases.map((p) => p.phase), ['settling', 'averaging', 'converged']);
        assert.equal(f.cells, 0, 'no rolls');
        assert.notEqual(f.picture_ready, 'flow', 'not called a flow');
        const region = await liveRegion(app);
        assert.equal(region.text, region.announce, 'the live region follows status()');
        assert.equal(region.text, 'no convection');
        assert.ok(
          f.intensity < 0.5 * convecting,
          `intensity ${f.intensity} ± ${f.intensity_err} mm/s, convecting ${convecting} mm/s`,
        );
      } finally {
        assert.equal(await set(0.7), null);
      }
    });

    test('logs no error', async (t) => {
      if (!app) return t.skip('the app did not start');
      assert.deepEqual(app.errors(), [], 'page errors or console errors');
    });

    // The app's `window.grainbox` hook (src/app/hook.rs): status() and set().
    test('window.grainbox.status() reports the running simulation', async (t) => {
      if (!app) return t.skip('the app did not start');
      const status = await waitForStatus(app, (s) => s.sim_time > 0 && s.events > 0 && s.fps > 0);
      console.log(`# ${run.name}: status ${JSON.stringify(summary(status))}`);
      for (const key of ['sim_time', 'events', 'n', 'params', 'fps', 'messages', 'query']) {
        assert.ok(key in status, `status has ${key}`);
      }
      assert.equal(status.n, 1000, 'the default scene has 1000 disks');
      assert.equal(status.params.alpha_w, 0.7, 'params are resolved: alpha_w');
      assert.equal(typeof status.params.g_eff, 'number', 'params are resolved: g_eff');
      assert.deepEqual(status.messages, [], 'no messages without a query string');
    });

    test('window.grainbox.set() changes a parameter as the slider does', async (t) => {
      if (!app) return t.skip('the app did not start');
      const set = (key, value) => app.page.evaluate(([k, v]) => window.grainbox.set(k, v), [key, value]);
      const before = await app.status();
      assert.equal(await set('alpha_w', 0.5), null, 'a good value: null');
      let status = await app.status();
      assert.equal(status.params.alpha_w, 0.5);
      assert.ok(status.sim_time >= before.sim_time, 'changed live, not restarted');
      assert.match(await set('alpha_w', 7), /alpha_w/, 'out of range: an error naming the key');
      assert.match(await set('n', 'banana'), /banana/, 'not a number: an error');
      assert.match(await set('n', '900000'), /fit/, 'too many disks for the box: an error');
      status = await app.status();
      assert.equal(status.params.alpha_w, 0.5, 'a refused value changes nothing');
      assert.equal(status.n, 1000, 'a refused value changes nothing');
      // The URL follows the controls (history.replaceState, at most every 0.3 s).
      await app.page.waitForFunction(() => location.search.includes('alpha_w=0.5'), null, {
        timeout: 10_000,
      });
      assert.deepEqual(app.errors(), [], 'page errors or console errors');
    });

    test('URL parameters set the initial state', async (t) => {
      if (run.name !== RUNS[0].name) return t.skip(`backend-independent: checked on ${RUNS[0].name}`);
      const fresh = await openApp(browser, `${server.url}?scene=experiment&n=500&alpha_w=0.5&tilt=0.08`);
      try {
        const status = await waitForStatus(fresh, (s) => s.sim_time > 0);
        assert.equal(status.scene, 'experiment');
        assert.equal(status.n, 500);
        assert.equal(status.params.alpha_w, 0.5);
        assert.equal(status.params.tilt, 0.08);
        assert.deepEqual(status.messages, []);
        assert.deepEqual(fresh.errors(), []);
      } finally {
        await fresh.page.close();
      }
    });

    test('a stalling setting from the URL shows a notice, not a frozen page', async (t) => {
      if (run.name !== RUNS[0].name) return t.skip(`backend-independent: checked on ${RUNS[0].name}`);
      // Both collapse guards off on a dense inelastic pile: an inelastic collapse.
      const query = 'n=300&lx=20&ly=60&g_eff=9810&alpha=0.6&alpha_w=0.5&base=elastic&tc=0&v_el=0';
      const fresh = await openApp(browser, `${server.url}?${query}`);
      try {
        const status = await waitForStatus(fresh, (s) => s.stall !== null && s.stall !== undefined);
        console.log(`# ${run.name}: stall: ${status.stall}`);
        assert.match(status.stall, /stalled at t = /);
        assert.match(status.stall, /collapse guards are off/);
        assert.ok(
          status.messages.some((m) => m.startsWith('A: ') && m.includes('paused until a change or a restart')),
          `the notice: ${JSON.stringify(status.messages)}`,
        );
        assert.deepEqual(fresh.errors(), []);
      } finally {
        await fresh.page.close();
      }
    });

    test('bad URL values show a message, are ignored, and crash nothing', async (t) => {
      if (run.name !== RUNS[0].name) return t.skip(`backend-independent: checked on ${RUNS[0].name}`);
      const fresh = await openApp(browser, `${server.url}?n=banana&alpha_w=7&tilt=0.08`);
      try {
        const status = await waitForStatus(fresh, (s) => s.sim_time > 0);
        const messages = status.messages.join('\n');
        console.log(`# ${run.name}: messages for a bad URL: ${JSON.stringify(status.messages)}`);
        assert.match(messages, /n=banana/);
        assert.match(messages, /alpha_w=7/);
        assert.equal(status.n, 1000, 'n=banana ignored');
        assert.equal(status.params.alpha_w, 0.7, 'alpha_w=7 ignored');
        assert.equal(status.params.tilt, 0.08, 'the good value still applies');
        await fresh.page.waitForTimeout(1000); // keeps running
        assert.ok((await fresh.status()).sim_time > status.sim_time, 'still running');
        assert.deepEqual(fresh.errors(), []);
      } finally {
        await fresh.page.close();
      }
    });

    let phone = null; // the 390×844 page, a touch screen, kept for the drawer's test

    test('on a phone and a tablet the simulation view fills the screen', async (t) => {
      if (run.name !== RUNS[0].name) return t.skip(`backend-independent: checked on ${RUNS[0].name}`);
      // Phone landscape, tablet portrait, phone portrait: the view spans ≥ 85 % of the
      // screen's width in portrait and of its height in landscape (the panel a drawer).
      // The phone in portrait, a touch screen, comes last: its page stays open for the
      // next test.
      for (const [width, height] of [[844, 390], [768, 1024], [390, 844]]) {
        const touch = width === 390;
        const fresh = await openApp(browser, server.url, {
          viewport: { width, height },
          pageOptions: touch ? { hasTouch: true, isMobile: true } : {},
        });
        let keep = false;
        try {
          const status = await waitForStatus(
            fresh,
            (s) => s.sim_time > 0 && Array.isArray(s.view) && s.view[2] > s.view[0],
          );
          const [x0, y0, x1, y1] = status.view;
          const portrait = height > width;
          const share = portrait ? (x1 - x0) / width : (y1 - y0) / height;
          const side = portrait ? 'width' : 'height';
          console.log(
            `# ${run.name}: ${width}×${height}: view ${JSON.stringify(status.view)}, ` +
              `${(100 * share).toFixed(0)} % of the ${side} (seed ${status.seed}, t = ${status.sim_time.toFixed(2)} s)`,
          );
          assert.ok(share >= 0.85, `${width}×${height}: the view spans ${(100 * share).toFixed(0)} % of the ${side}`);
          assert.deepEqual(fresh.errors(), []);
          keep = touch;
        } finally {
          if (keep) phone = fresh;
          else await fresh.page.close();
        }
      }
    });

    test('on a phone, a tap opens the drawer and a finger drags the α_w slider', async (t) => {
      if (run.name !== RUNS[0].name) return t.skip(`backend-independent: checked on ${RUNS[0].name}`);
      if (!phone) return t.skip('no 390×844 page (the test of the phone view failed)');
      const started = Date.now();
      try {
        await withSeedOnFailure(phone, async () => {
          let status = await waitForStatus(phone, (s) => s.sim_time > 0 && s.drawer_button !== null);
          assert.equal(status.drawer_open, false, 'the drawer starts shut');
          assert.equal(status.sliders.alpha_w, undefined, 'no slider drawn while it is shut');
          const at = centre(status.drawer_button);
          await phone.page.touchscreen.tap(at.x, at.y);
          status = await waitForStatus(phone, (s) => s.drawer_open === true && s.sliders.alpha_w?.visible, 10_000);
          const cdp = await touchSession(phone.page);
          const opened = Date.now();
          await dragAndCheck(phone, 'alpha_w', 0.95, (page, place, value) => touchDragSlider(page, cdp, place, value));
          console.log(`# ${run.name}: phone: the drawer open after ${opened - started} ms, the touch drag took ${Date.now() - opened} ms`);
          assert.deepEqual(phone.errors(), []);
        });
      } finally {
        await phone.page.close();
        phone = null;
      }
    });

    // The sliders themselves, with real pointer events where status().sliders says the
    // last frame drew them: each move reaches the running simulation (no restart).
    test('dragging the α_w, tilt, frequency and N sliders with the mouse changes the running simulation', async (t) => {
      if (run.name !== RUNS[0].name) return t.skip(`backend-independent: checked on ${RUNS[0].name}`);
      if (!app) return t.skip('the app did not start');
      await withSeedOnFailure(app, async () => {
        for (const [key, value] of [['alpha_w', 0.95], ['alpha_w', 0.7], ['tilt', 0.12], ['freq', 60], ['n', 1500]]) {
          const { status } = await dragAndCheck(app, key, value, mouseDragSlider);
          if (key === 'n') assert.equal(status.n, status.params.n, 'the disks are in the simulation');
        }
        assert.deepEqual(app.errors(), [], 'page errors or console errors');
      });
    });
  });
}

/**
 * Drags the slider of `key` to `value` with `drag(page, place, value)` (mouseDragSlider or
 * a touch drag) and waits until status().params[key] is within one slider step of it;
 * checks that the simulation went on (its clock did not restart). Resolves to the
 * status then and the place dragged.
 */
async function dragAndCheck(app, key, value, drag) {
  const before = await waitForStatus(app, (s) => s.sliders?.[key]?.visible === true, 10_000);
  const place = before.sliders[key];
  const step = sliderStep(place, value);
  const near = (s) => Math.abs(s.params[key] - value) <= step * 1.001 + 1e-12;
  const started = Date.now();
  await drag(app.page, place, value);
  const status = await waitForStatus(app, near, 10_000).catch(async (e) => {
    const now = await app.status();
    throw new Error(
      `${key}: dragged to ${value} (a step is ${step.toPrecision(3)}), status says ${now?.params?.[key]} ` +
        `(was ${before.params[key]}; slider ${JSON.stringify(place)})\n${e.message.slice(0, 300)}`,
    );
  });
  console.log(
    `# ${key}: slider dragged ${before.params[key]} → ${value}: status ${status.params[key]} ` +
      `(step ${step.toPrecision(3)}), t ${before.sim_time.toFixed(2)} → ${status.sim_time.toFixed(2)} s, ` +
      `${Date.now() - started} ms`,
  );
  assert.ok(status.sim_time >= before.sim_time, `${key}: changed live, not restarted`);
  assert.equal(status.seed, before.seed, `${key}: same seed`);
  return { status, place };
}

/** Runs `body`; if it throws, adds the app's seed and simulated time to the error. */
async function withSeedOnFailure(app, body) {
  try {
    await body();
  } catch (e) {
    const s = await app.status().catch(() => null);
    e.message += `\n(seed ${s?.seed}, simulated time ${s?.sim_time?.toFixed(3)} s, scene ${s?.scene})`;
    throw e;
  }
}

/**
 * Where the rolls are in the screenshot `image` (decoded), against the senses
 * status().fields reports: ψ = −∫ p_y dx from the left wall (crates/grainbox-measure,
 * analysis.rs), so a gas going down along the left wall makes ψ > 0 (PSI_POS) in the left
 * half of the box and, going down along the right wall, ψ < 0 (PSI_NEG) in the right
 * half; going up, the other way round. Most pixels of each colour must lie in their half
 * (the box as status().box gives it, split at its middle).
 */
function rollsWhereStatusSays(image, status, scale, name) {
  const f = status.fields;
  const [x0, y0, x1, y1] = status.box.map((v) => v * scale);
  const mid = 0.5 * (x0 + x1);
  const left = crop(image, [x0, y0, mid, y1]);
  const right = crop(image, [mid, y0, x1, y1]);
  const expected = {
    left: f.side_flow_left === 'down' ? 'psiPos' : 'psiNeg',
    right: f.side_flow_right === 'down' ? 'psiNeg' : 'psiPos',
  };
  const n = {
    psiPos: { left: countNear(left, PSI_POS), right: countNear(right, PSI_POS) },
    psiNeg: { left: countNear(left, PSI_NEG), right: countNear(right, PSI_NEG) },
  };
  console.log(`# ${name}: rolls by half of the box ${JSON.stringify({ box: status.box, senses: [f.side_flow_left, f.side_flow_right], expected, n })}`);
  assert.ok(['down', 'up'].includes(f.side_flow_left) && ['down', 'up'].includes(f.side_flow_right), 'both senses known');
  assert.notEqual(expected.left, expected.right, 'two counter-rotating rolls');
  for (const [half, colour] of Object.entries(expected)) {
    const c = n[colour];
    const share = c[half] / (c.left + c.right);
    assert.ok(
      share >= 0.8,
      `${colour} (${colour === 'psiPos' ? 'ψ > 0' : 'ψ < 0'}) contours: ${(100 * share).toFixed(0)} % in the ` +
        `${half} half (${c.left} px left, ${c.right} px right), the gas going ${f[`side_flow_${half}`]} ` +
        `along the ${half} wall (seed ${status.seed}, t = ${status.sim_time.toFixed(2)} s)`,
    );
  }
}

/** Polls `window.grainbox.status()` until `accept(status)` holds; throws with the last
 *  status after `timeout` ms. */
async function waitForStatus(app, accept, timeout = 30_000) {
  const end = Date.now() + timeout;
  let status = null;
  while (Date.now() < end) {
    status = await app.status();
    if (status && accept(status)) return status;
    await app.page.waitForTimeout(200);
  }
  throw new Error(`window.grainbox.status() never matched; last: ${JSON.stringify(status)}`);
}

/** The status without its bulky parts, for the log. */
function summary(status) {
  const { params, counters, fields, ...rest } = status;
  return rest;
}

describe('grainbox without WebGPU or WebGL', () => {
  let browser;

  before(async () => {
    browser = await launchChromium(NO_GRAPHICS_FLAGS);
  });

  after(async () => {
    await browser?.close();
  });

  test('shows a readable error on the page', async () => {
    const app = await loadApp(browser, server.url);
    console.log(`# no graphics: the page says: ${JSON.stringify(app.shownError)}`);
    assert.notEqual(app.shownError, null, '#error_text is shown');
    assert.match(app.shownError, /could not start/);
    assert.match(app.shownError, /WebGPU or WebGL2/);
    assert.equal(await app.page.locator('#loading_text').count(), 0, '#loading_text is removed');
  });
});
