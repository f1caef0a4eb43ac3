// Time to picture in headless Chromium: the browser half of `grainbox bench picture`.
// A benchmark, not a test: it prints a table and writes DIR/picture-browser.csv.
//
//   target/release/grainbox bench picture --out target/bench-picture   # references first
//   trunk build --release                                              # dist/
//   node tests/browser/picture.bench.mjs target/bench-picture [webgl2|webgpu] [--throttle N]
//
// --throttle N slows the page's CPU N times (Chrome DevTools Protocol
// Emulation.setCPUThrottlingRate, set before each navigation): N = 4 stands for a
// classroom Chromebook. The table then also says how long the picture took after the
// hook (window.grainbox) appeared, which the targets are about (rolls ≤ 3 s after
// the hook, a change ≤ 5 s).
//
// For each case of the native table it opens the page afresh. "Opening" is timed from
// the navigation's start; a change is made once the opening picture is ready (phase
// "converged", untimed) with window.grainbox.set(), and timed from that call. The
// picture is there when status().reference.correlation (the app's flow against the
// converged reference, handed over with window.grainbox.reference()) reaches 0.9, or,
// for the change that kills the convection, when the intensity is within 2 of its own
// standard errors of the reference's. Status is polled every POLL_MS ms, so times are
// good to about that. Then window.grainbox.bench(3) measures the core's top speed in the
// page, next to the native figure of DIR/core-speed.json.

import { readFileSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

import { WEBGL2_FLAGS, WEBGPU_FLAGS, grainboxStatus, launchChromium, openApp, serveDir } from './lib.mjs';

const REPO = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
/** `--throttle N` (or `--throttle=N`) out of the arguments, and the positional rest. */
function parseArgs(argv) {
  const rest = [];
  let throttle = 1;
  for (let i = 0; i < argv.length; i++) {
    const m = /^--throttle(?:=(.*))?$/.exec(argv[i]);
    if (!m) {
      rest.push(argv[i]);
      continue;
    }
    const value = m[1] ?? argv[++i];
    throttle = Number(value);
    if (!(throttle >= 1)) throw new Error(`--throttle ${value}: a number ≥ 1 (1 = no throttling)`);
  }
  return { rest, throttle };
}
const ARGS = parseArgs(process.argv.slice(2));
const DIR = resolve(ARGS.rest[0] ?? join(REPO, 'target', 'bench-picture'));
const FLAGS = ARGS.rest[1] === 'webgpu' ? WEBGPU_FLAGS : WEBGL2_FLAGS;
const THROTTLE = ARGS.throttle;

/** Slows the page's CPU THROTTLE times before it loads (nothing when THROTTLE is 1). */
async function throttle(page) {
  if (THROTTLE === 1) return;
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Emulation.setCPUThrottlingRate', { rate: THROTTLE });
}
const DIST = resolve(process.env.GRAINBOX_DIST ?? join(REPO, 'dist'));
const POLL_MS = 50;
const TIMEOUT_MS = 60_000;

/** The native table's cases: URL query to open with, change, criterion, reference file. */
const CASES = [
  { name: 'opening experiment', query: '', change: null, criterion: 'correlation', ref: 'opening-experiment' },
  { name: 'alpha_w 0.7 -> 1.0', query: '', change: ['alpha_w', 1], criterion: 'intensity', ref: 'alpha-w-0-7-1-0' },
  { name: 'alpha_w 1.0 -> 0.7', query: '&alpha_w=1', change: ['alpha_w', 0.7], criterion: 'correlation', ref: 'alpha-w-1-0-0-7' },
  { name: 'tilt 0.05 -> 0.12', query: '', change: ['tilt', 0.12], criterion: 'correlation', ref: 'tilt-0-05-0-12' },
];

function reached(status, criterion) {
  const r = status?.reference;
  if (!r) return false;
  if (criterion === 'correlation') return r.correlation !== null && r.correlation >= 0.9;
  const f = status.fields;
  return (
    f !== null && f.intensity !== null && f.intensity_err !== null &&
    Math.abs(f.intensity - r.intensity) <= 2 * f.intensity_err
  );
}

/** Polls the page until `accept(status)`; the ms it took from `t0`, or null on timeout. */
async function until(page, t0, accept) {
  while (Date.now() - t0 < TIMEOUT_MS) {
    const s = await grainboxStatus(page).catch(() => null);
    if (s && accept(s)) return { ms: Date.now() - t0, status: s };
    await page.waitForTimeout(POLL_MS);
  }
  return { ms: null, status: null };
}

const server = await serveDir(DIST);
const browser = await launchChromium(FLAGS);
const rows = [];
try {
  for (const c of CASES) {
    const reference = readFileSync(join(DIR, `reference-${c.ref}.json`), 'utf8');
    const t0 = Date.now();
    const app = await openApp(browser, `${server.url}?scene=experiment${c.query}`, { beforeGoto: throttle });
    const page = app.page;
    await page.waitForFunction(() => window.grainbox !== undefined);
    const loaded = Date.now() - t0;
    const error = await page.evaluate((r) => window.grainbox.reference(r), reference);
    if (error !== null) throw new Error(`reference ${c.ref}: ${error}`);
    let start = t0;
    if (c.change) {
      const ready = await until(page, t0, (s) => s.phase === 'converged');
      if (ready.ms === null) throw new Error(`${c.name}: the opening never converged`);
      start = Date.now();
      const e = await page.evaluate(([k, v]) => window.grainbox.set(k, v), c.change);
      if (e !== null) throw new Error(`${c.name}: set refused: ${e}`);
    }
    const got = await until(page, start, (s) => reached(s, c.criterion));
    const conv = await until(page, start, (s) => s.phase === 'converged');
    const fps = got.status?.fps ?? NaN;
    // The opening's picture after the hook appeared (a change is timed from its call).
    const afterHook = got.ms === null ? null : c.change ? got.ms : got.ms - loaded;
    rows.push({ ...c, loaded, picture: got.ms, afterHook, converged: conv.ms, fps, app: conv.status?.time_to_picture });
    console.log(
      `${c.name.padEnd(22)} picture ${got.ms === null ? '–' : (got.ms / 1000).toFixed(2)} s` +
        ` (${afterHook === null ? '–' : (afterHook / 1000).toFixed(2)} s after the hook or the change)` +
        `  (page loaded in ${(loaded / 1000).toFixed(2)} s; app converged after ` +
        `${conv.ms === null ? '–' : (conv.ms / 1000).toFixed(2)} s; ${fps.toFixed(1)} fps)`,
    );
    await page.close();
  }
  // The core's top speed in the page.
  const app = await openApp(browser, `${server.url}?scene=experiment`, { beforeGoto: throttle });
  await until(app.page, Date.now(), (s) => s.phase === 'converged');
  const speed = JSON.parse(await app.page.evaluate(() => window.grainbox.bench(3)));
  let native = null;
  try {
    native = JSON.parse(readFileSync(join(DIR, 'core-speed.json'), 'utf8'));
  } catch {}
  console.log(
    `core speed in the page: ${(speed.events_per_s / 1e6).toFixed(2)} M events/s, ` +
      `${speed.sim_per_wall.toFixed(1)} simulated s per wall s` +
      (native ? `; native ${(native.events_per_s / 1e6).toFixed(2)} M events/s: wasm/native = ` +
        `${(speed.events_per_s / native.events_per_s).toFixed(2)}` : ''),
  );
  const csv = ['case,picture_s,after_hook_s,converged_s,page_load_s,fps,cpu_throttle']
    .concat(
      rows.map((r) =>
        [r.name, r.picture / 1000, r.afterHook / 1000, r.converged / 1000, r.loaded / 1000, r.fps.toFixed(1), THROTTLE].join(','),
      ),
    )
    .concat([`core_speed_events_per_s,${speed.events_per_s},,,,,${THROTTLE}`])
    .join('\n');
  const name = THROTTLE === 1 ? 'picture-browser.csv' : `picture-browser-throttle-${THROTTLE}.csv`;
  writeFileSync(join(DIR, name), csv + '\n');
} finally {
  await browser.close();
  await server.close();
}
