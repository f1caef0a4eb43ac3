// Smoke test of the web build: the app starts in headless Chromium, once on WebGL2 and once
// on WebGPU (both on SwiftShader, a software GPU), draws something, and logs no error; and
// in a browser with neither, it says so on the page instead of spinning forever.
//
//   node --test tests/browser/smoke.test.mjs       (scripts/test runs it after trunk build)
//
// Environment:
//   GRAINBOX_DIST        the built site to serve (default: dist/ at the repository root)
//   GRAINBOX_CHROMIUM    the browser (default: /usr/bin/chromium)
//   GRAINBOX_SHOTS       where screenshots go (default: target/browser-test/)
//   GRAINBOX_SETTLE_MS   how long the app runs before the screenshot (default: 3000)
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
  colourStats,
  decodePng,
  launchChromium,
  loadApp,
  openApp,
  serveDir,
} from './lib.mjs';

const REPO = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
const DIST = resolve(process.env.GRAINBOX_DIST ?? join(REPO, 'dist'));
const SHOTS = resolve(process.env.GRAINBOX_SHOTS ?? join(REPO, 'target', 'browser-test'));
const SETTLE_MS = Number(process.env.GRAINBOX_SETTLE_MS ?? 3000);
const ANY_BACKEND = process.env.GRAINBOX_ANY_BACKEND === '1';

/** One browser configuration per run, and the backend wgpu should pick: the same checks on each. */
const RUNS = [
  { name: 'webgl2', flags: WEBGL2_FLAGS, backend: 'WebGL2' },
  { name: 'webgpu', flags: WEBGPU_FLAGS, backend: 'WebGPU' },
];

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
      console.log(`# ${run.name}: rendering with ${graphics.backend}: ${JSON.stringify(graphics)}`);
      if (graphics.backend !== run.backend && ANY_BACKEND) {
        t.diagnostic(`wanted ${run.backend}, got ${graphics.backend} (allowed: GRAINBOX_ANY_BACKEND=1)`);
        return;
      }
      assert.equal(graphics.backend, run.backend, 'the backend wgpu picked');
    });

    test('draws something that is not blank', async (t) => {
      if (!app) return t.skip('the app did not start');
      await app.page.waitForTimeout(SETTLE_MS); // let it run a few seconds of frames
      const png = await app.canvasScreenshot();
      const file = join(SHOTS, `${run.name}.png`);
      writeFileSync(file, png);
      const stats = colourStats(decodePng(png));
      console.log(`# ${run.name}: screenshot ${file}: ${JSON.stringify(stats)}`);
      assertNotBlank(stats);
    });

    test('logs no error', async (t) => {
      if (!app) return t.skip('the app did not start');
      assert.deepEqual(app.errors(), [], 'page errors or console errors');
    });

    // More checks go here, e.g. once the app has its `window.grainbox.status()` hook:
    //   const status = await app.status();
    //   assert.ok(status.events > 0);
  });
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
