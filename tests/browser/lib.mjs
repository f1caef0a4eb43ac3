// Helpers for the browser tests of the grainbox web build (dist/, made by `trunk build`).
//
// Each helper does one thing, so that a new test is a few lines:
//
//   const server = await serveDir(DIST);
//   const browser = await launchChromium(WEBGL2_FLAGS);
//   const app = await openApp(browser, server.url);   // waits until the app runs
//   const png = await app.canvasScreenshot();
//   assertNotBlank(colourStats(decodePng(png)));
//   assert.deepEqual(app.errors(), []);
//
// Nothing here downloads a browser: playwright-core drives Debian's /usr/bin/chromium.

import { createServer } from 'node:http';
import { readFile, stat } from 'node:fs/promises';
import { extname, join, normalize, resolve, sep } from 'node:path';
import { inflateSync } from 'node:zlib';
import { chromium } from 'playwright-core';

/** The Chromium that scripts/test installs (Debian's `chromium` package). */
export const CHROMIUM = process.env.GRAINBOX_CHROMIUM ?? '/usr/bin/chromium';

/** Flags every run uses: headless, as root, and no connections to Google's services
 *  (this machine's network is closed: without these, Chromium retries them endlessly). */
export const BASE_FLAGS = [
  '--headless',
  '--no-sandbox',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
];

/** No GPU: WebGPU is unavailable, so wgpu falls back to WebGL2 (on SwiftShader). */
export const WEBGL2_FLAGS = [...BASE_FLAGS, '--disable-gpu', '--enable-unsafe-swiftshader'];

/** WebGPU on SwiftShader's Vulkan: a software GPU, so it works on a machine without one. */
export const WEBGPU_FLAGS = [
  ...BASE_FLAGS,
  '--enable-unsafe-webgpu',
  '--enable-features=Vulkan',
  '--use-vulkan=swiftshader',
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
];

/** Neither WebGPU nor WebGL: the app cannot start, and must say so on the page. */
export const NO_GRAPHICS_FLAGS = [...BASE_FLAGS, '--disable-gpu', '--disable-webgl', '--disable-webgl2'];

/** wasm on a software GPU starts slowly: allow a minute before calling the start failed. */
export const START_TIMEOUT_MS = 60_000;

const MIME_TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.wasm': 'application/wasm', // needed for WebAssembly.instantiateStreaming
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.png': 'image/png',
  '.ico': 'image/x-icon',
  '.svg': 'image/svg+xml',
};

/**
 * Serves the files under `root` on 127.0.0.1 at a free port.
 * Resolves to `{ url, close() }`; `url` ends with a slash.
 */
export async function serveDir(root) {
  root = resolve(root);
  const server = createServer(async (req, res) => {
    try {
      const path = decodeURIComponent(new URL(req.url, 'http://x').pathname);
      let file = normalize(join(root, path));
      if (file !== root && !file.startsWith(root + sep)) {
        res.writeHead(403).end();
        return;
      }
      if ((await stat(file).catch(() => null))?.isDirectory()) file = join(file, 'index.html');
      const body = await readFile(file);
      res.writeHead(200, {
        'content-type': MIME_TYPES[extname(file)] ?? 'application/octet-stream',
        'cache-control': 'no-store',
      });
      res.end(body);
    } catch {
      res.writeHead(404, { 'content-type': 'text/plain' }).end('not found');
    }
  });
  await new Promise((ok, fail) => {
    server.once('error', fail);
    server.listen(0, '127.0.0.1', ok);
  });
  const { port } = server.address();
  return {
    url: `http://127.0.0.1:${port}/`,
    close: () => new Promise((ok) => server.close(ok)),
  };
}

/** Launches Debian's Chromium with `flags`, in a fresh temporary profile. */
export async function launchChromium(flags) {
  return chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: flags,
    timeout: 60_000,
  });
}

/**
 * Opens `url` in a new page and waits until the app has started or failed: started is
 * `#loading_text` removed by src/main.rs with `#error_text` still hidden; failed is
 * `#error_text` shown. Collects every console message and page error from the first
 * moment on. Throws only on a timeout; see `openApp` for the usual case.
 *
 * Resolves to an object with:
 * - `page`: the playwright Page;
 * - `shownError`: the text of `#error_text` if the page shows it, else null;
 * - `console`: every console message so far, as `{ type, text }`;
 * - `errors()`: page errors and console messages of type error, as strings;
 * - `canvasScreenshot()`: a PNG (Buffer) of the canvas;
 * - `backend()`: the backend and adapter wgpu chose, as the app reports them (see
 *   `graphicsInfo`);
 * - `status()`: `window.grainbox.status()` if the app provides it, else null.
 */
export async function loadApp(
  browser,
  url,
  { timeout = START_TIMEOUT_MS, viewport, beforeGoto, pageOptions = {} } = {},
) {
  // pageOptions: more of playwright's newPage options, e.g. a phone's
  // `{ hasTouch: true, isMobile: true }`.
  const page = await browser.newPage({ viewport: viewport ?? { width: 1024, height: 768 }, ...pageOptions });
  // E.g. CPU throttling, which must be on before the page starts loading.
  if (beforeGoto) await beforeGoto(page);
  const consoleMessages = [];
  const pageErrors = [];
  page.on('console', (msg) => consoleMessages.push({ type: msg.type(), text: msg.text() }));
  page.on('pageerror', (err) => pageErrors.push(String(err?.stack ?? err)));

  const app = {
    page,
    shownError: null,
    console: consoleMessages,
    errors: () => [
      ...pageErrors.map((e) => `pageerror: ${e}`),
      ...consoleMessages.filter((m) => m.type === 'error').map((m) => `console.error: ${m.text}`),
    ],
    canvasScreenshot: () => page.locator('#the_canvas_id').screenshot(),
    backend: () => graphicsInfo(page, consoleMessages),
    status: () => grainboxStatus(page),
  };

  await page.goto(url, { waitUntil: 'load', timeout });
  // Started (loading text gone) or failed (error text shown), whichever comes first.
  await page
    .waitForFunction(
      () => !document.getElementById('loading_text') || !document.getElementById('error_text')?.hidden,
      null,
      { timeout, polling: 250 },
    )
    .catch((err) => {
      throw new Error(
        `the app neither started nor failed within ${timeout / 1000} s: ${err.message}\n` +
          describeLog(app),
      );
    });
  app.shownError = await page.evaluate(() => {
    const box = document.getElementById('error_text');
    return box && !box.hidden ? box.textContent : null;
  });
  return app;
}

/** Like `loadApp`, but throws unless the app started (no error shown on the page). */
export async function openApp(browser, url, options = {}) {
  const app = await loadApp(browser, url, options);
  if (app.shownError !== null) {
    throw new Error(`the page shows an error: ${app.shownError}\n` + describeLog(app));
  }
  return app;
}

/** A readable dump of what the page logged, for failure messages. */
export function describeLog(app) {
  const lines = app.console.map((m) => `  [${m.type}] ${m.text}`);
  const errors = app.errors().filter((e) => e.startsWith('pageerror'));
  return ['console:', ...lines, ...errors.map((e) => `  ${e}`)].join('\n');
}

/**
 * What wgpu renders with, as the app reports it: `{ backend, adapter, loggedAdapter }`.
 * - `backend`: wgpu's own name of the backend it chose, from its adapter info
 *   (`window.grainbox.status().backend`): "webgpu" or "gl" (WebGL2); null when the app
 *   does not say (no status yet, or no wgpu render state);
 * - `adapter`: the adapter's name and driver, from the same adapter info;
 * - `loggedAdapter`: the adapter line egui-wgpu logged, if any (for the log only: it warns
 *   only about software adapters).
 * Nothing here is guessed from what the browser supports.
 */
export async function graphicsInfo(page, consoleMessages) {
  const status = await grainboxStatus(page);
  const line = consoleMessages
    .map((m) => m.text)
    .find((t) => t.includes('wgpu adapter:') || t.includes('Software rasterizer detected'));
  return {
    backend: status?.backend ?? null,
    adapter: status?.adapter ?? null,
    loggedAdapter: line ? line.replace(/^.*?(wgpu adapter:|Software rasterizer detected[^.]*\.)\s*/, '') : null,
  };
}

/** `window.grainbox.status()` as an object, or null if the app has no such hook (yet). */
export async function grainboxStatus(page) {
  return page.evaluate(() => {
    const hook = window.grainbox?.status;
    if (typeof hook !== 'function') return null;
    const status = hook();
    return typeof status === 'string' ? JSON.parse(status) : status;
  });
}

// ---------------------------------------------------------------------------------------
// Real input on the app's controls, aimed at where `status()` says the last frame drew
// them (src/app/places.rs): `sliders[key]` = { rect, travel, min, max, log, integer,
// value, visible }, rectangles [x0, y0, x1, y1] in CSS px; `drawer_button` likewise.

/** Resolves after `n` animation frames of the page (eframe draws in one; at a few frames
 *  per second on a software GPU this is what "wait for the next frame" takes). */
export async function afterFrames(page, n = 2) {
  await page.evaluate(
    (n) =>
      new Promise((done) => {
        const next = (k) => (k === 0 ? done() : requestAnimationFrame(() => next(k - 1)));
        next(n);
      }),
    n,
  );
}

/** The x (CSS px) of a slider's handle centre for `value`: linear along `place.travel`,
 *  or by decades for a logarithmic slider, as egui maps them (clamped to the rail). */
export function sliderX(place, value) {
  const { min, max, log, travel: [a, b] } = place;
  const t = log
    ? (Math.log(Math.max(value, min)) - Math.log(min)) / (Math.log(max) - Math.log(min))
    : (value - min) / (max - min);
  return a + (b - a) * Math.min(1, Math.max(0, t));
}

/** The change of value one CSS px of a slider's rail makes near `value` ("one step": a
 *  pointer lands within a pixel, egui picks the roundest value there). */
export function sliderStep(place, value) {
  const { min, max } = place;
  const dv = 1e-3 * (max - min);
  const [lo, hi] = [Math.max(min, value - dv), Math.min(max, value + dv)];
  return (hi - lo) / Math.abs(sliderX(place, hi) - sliderX(place, lo));
}

/** The middle of a rectangle [x0, y0, x1, y1]. */
export function centre([x0, y0, x1, y1]) {
  return { x: 0.5 * (x0 + x1), y: 0.5 * (y0 + y1) };
}

/** Points from `from` to `to` in `steps` equal moves (not including `from`). */
function path(from, to, steps) {
  return Array.from({ length: steps }, (_, i) => {
    const f = (i + 1) / steps;
    return { x: from.x + f * (to.x - from.x), y: from.y + f * (to.y - from.y) };
  });
}

/**
 * Drags the handle of the slider `place` (from `status().sliders`) to `value` with the
 * mouse: presses on the handle where it stands, moves in `steps` steps, each in a frame
 * of its own, and lets go after the last has been drawn. Resolves to the x it let go at
 * (eframe runs a frame at once on pointerdown and pointerup; the moves wait for the next).
 */
export async function mouseDragSlider(page, place, value, steps = 2) {
  const from = { x: sliderX(place, place.value), y: centre(place.rect).y };
  const to = { x: sliderX(place, value), y: from.y };
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  for (const [i, p] of path(from, to, steps).entries()) {
    await page.mouse.move(p.x, p.y);
    await afterFrames(page, i + 1 === steps ? 2 : 1);
  }
  await page.mouse.up();
  return to.x;
}

/** A CDP session of `page` for raw touch input (`Input.dispatchTouchEvent`); the page
 *  must have been opened with `hasTouch: true`. */
export async function touchSession(page) {
  return page.context().newCDPSession(page);
}

/**
 * Drags the slider `place` to `value` with one finger, as a phone reports it: CDP
 * `Input.dispatchTouchEvent` touchStart on the handle, touchMoves, touchEnd, each in a
 * frame of its own, the end after the last move has been drawn. Resolves to the x the
 * finger lifted at.
 */
export async function touchDragSlider(page, cdp, place, value, steps = 2) {
  const from = { x: sliderX(place, place.value), y: centre(place.rect).y };
  const to = { x: sliderX(place, value), y: from.y };
  const touch = (type, p) =>
    cdp.send('Input.dispatchTouchEvent', { type, touchPoints: p ? [{ x: p.x, y: p.y, id: 1 }] : [] });
  await touch('touchStart', from);
  await afterFrames(page, 1);
  for (const [i, p] of path(from, to, steps).entries()) {
    await touch('touchMove', p);
    await afterFrames(page, i + 1 === steps ? 2 : 1);
  }
  await touch('touchEnd', null);
  return to.x;
}

// ---------------------------------------------------------------------------------------
// PNG decoding (screenshots only: 8-bit greyscale, RGB or RGBA, not interlaced).

/** Decodes a PNG into `{ width, height, channels, data }`, data holding the raw samples. */
export function decodePng(png) {
  const SIGNATURE = Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
  if (!png.subarray(0, 8).equals(SIGNATURE)) throw new Error('not a PNG');
  let offset = 8;
  let header = null;
  const idat = [];
  while (offset < png.length) {
    const length = png.readUInt32BE(offset);
    const type = png.toString('latin1', offset + 4, offset + 8);
    const body = png.subarray(offset + 8, offset + 8 + length);
    if (type === 'IHDR') {
      header = {
        width: body.readUInt32BE(0),
        height: body.readUInt32BE(4),
        bitDepth: body[8],
        colourType: body[9],
        interlace: body[12],
      };
    } else if (type === 'IDAT') {
      idat.push(body);
    } else if (type === 'IEND') {
      break;
    }
    offset += 12 + length;
  }
  if (!header) throw new Error('PNG without IHDR');
  const channels = { 0: 1, 2: 3, 4: 2, 6: 4 }[header.colourType];
  if (header.bitDepth !== 8 || !channels || header.interlace !== 0) {
    throw new Error(`unsupported PNG: ${JSON.stringify(header)}`);
  }
  const { width, height } = header;
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const data = Buffer.alloc(stride * height);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const out = data.subarray(y * stride, (y + 1) * stride);
    const prev = y > 0 ? data.subarray((y - 1) * stride, y * stride) : Buffer.alloc(stride);
    for (let i = 0; i < stride; i++) {
      const a = i >= channels ? out[i - channels] : 0;
      const b = prev[i];
      const c = i >= channels ? prev[i - channels] : 0;
      let value;
      switch (filter) {
        case 0: value = line[i]; break;
        case 1: value = line[i] + a; break;
        case 2: value = line[i] + b; break;
        case 3: value = line[i] + ((a + b) >> 1); break;
        case 4: {
          const p = a + b - c;
          const pa = Math.abs(p - a);
          const pb = Math.abs(p - b);
          const pc = Math.abs(p - c);
          value = line[i] + (pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
          break;
        }
        default: throw new Error(`bad PNG filter ${filter} on row ${y}`);
      }
      out[i] = value & 0xff;
    }
  }
  return { width, height, channels, data };
}

/**
 * The part of a decoded image inside `[x0, y0, x1, y1]` (pixels; clamped to the image),
 * as a decoded image of its own.
 */
export function crop({ width, height, channels, data }, [x0, y0, x1, y1]) {
  const [a, b] = [Math.max(0, Math.floor(x0)), Math.max(0, Math.floor(y0))];
  const [c, d] = [Math.min(width, Math.ceil(x1)), Math.min(height, Math.ceil(y1))];
  const w = Math.max(0, c - a);
  const h = Math.max(0, d - b);
  const out = new Uint8Array(w * h * channels);
  for (let y = 0; y < h; y++) {
    const from = ((b + y) * width + a) * channels;
    out.set(data.subarray(from, from + w * channels), y * w * channels);
  }
  return { width: w, height: h, channels, data: out };
}

/** How many pixels of a decoded image are within `tolerance` (per channel) of `rgb`. */
export function countNear({ channels, data }, [r, g, b], tolerance = 40) {
  let n = 0;
  for (let i = 0; i < data.length; i += channels) {
    if (
      Math.abs(data[i] - r) <= tolerance &&
      Math.abs(data[i + 1] - g) <= tolerance &&
      Math.abs(data[i + 2] - b) <= tolerance
    ) {
      n++;
    }
  }
  return n;
}

/**
 * Colour statistics of a decoded image: `{ pixels, distinct, dominant, dominantShare }`,
 * `dominant` being the commonest colour as "#rrggbb(aa)" and `dominantShare` its share.
 */
export function colourStats({ width, height, channels, data }) {
  const counts = new Map();
  for (let i = 0; i < data.length; i += channels) {
    let key = 0;
    for (let c = 0; c < channels; c++) key = key * 256 + data[i + c];
    counts.set(key, (counts.get(key) ?? 0) + 1);
  }
  let dominantKey = 0;
  let dominantCount = 0;
  for (const [key, count] of counts) {
    if (count > dominantCount) [dominantKey, dominantCount] = [key, count];
  }
  const pixels = width * height;
  return {
    pixels,
    distinct: counts.size,
    dominant: '#' + dominantKey.toString(16).padStart(2 * channels, '0'),
    dominantShare: dominantCount / pixels,
  };
}

/**
 * Throws if the image looks blank: fewer than `minColours` colours, or fewer than
 * `minOtherPixels` pixels that differ from the commonest colour, or that colour covering
 * more than `maxShare` of the image. The defaults are loose (a single line of text on an
 * empty panel passes); tests of a real picture pass tighter ones.
 */
export function assertNotBlank(stats, { minColours = 3, minOtherPixels = 100, maxShare = 0.9999 } = {}) {
  const others = Math.round(stats.pixels * (1 - stats.dominantShare));
  if (stats.distinct < minColours || others < minOtherPixels || stats.dominantShare > maxShare) {
    throw new Error(
      `the canvas looks blank: ${stats.distinct} colours, ${stats.dominant} covers ` +
        `${(100 * stats.dominantShare).toFixed(3)} %, ${others} other pixels (want ≥ ${minColours} ` +
        `colours, ≥ ${minOtherPixels} other pixels, none over ${(100 * maxShare).toFixed(2)} %)`,
    );
  }
}
