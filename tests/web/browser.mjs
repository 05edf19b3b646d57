// What the browser tests share (browser_test.mjs, anim_browser_test.mjs): the requirements
// (Debian's Chromium, web/node_modules), `stereotoon view` as the server, Chromium through
// playwright-core (no browser download) and the page helpers that wait for drawn frames.
import fs from 'node:fs';
import path from 'node:path';
import { spawn } from 'node:child_process';
import { createRequire } from 'node:module';
import { readPng } from './images.mjs';

export const CHROMIUM = process.env.STEREOTOON_CHROMIUM || '/usr/bin/chromium';

// Exit 77 (skipped) when Chromium or an npm package is missing outside CI; with CI=true
// their absence fails (exit 1).
export function requireBrowser(name, src, extraModules = []) {
  const inCi = process.env.CI === 'true';
  const skipOrFail = (message) => {
    if (inCi) {
      console.error(`${name}: FAIL ${message} (CI=true: required)`);
      process.exit(1);
    }
    console.log(`${name}: SKIP ${message}`);
    process.exit(77);
  };
  if (!fs.existsSync(CHROMIUM)) skipOrFail(`${CHROMIUM} not found (Debian package chromium: scripts/install-deps.sh)`);
  const webDir = path.join(src, 'web');
  for (const p of [path.join(webDir, 'node_modules/playwright-core'), path.join(webDir, 'node_modules/three'), ...extraModules])
    if (!fs.existsSync(p)) skipOrFail(`${p} missing (scripts/install-npm.sh)`);
  return createRequire(path.join(webDir, 'package.json'))('playwright-core');
}

// `stereotoon view FILE --port 0`; resolves to { server, url } once it printed its URL.
export async function startView(bin, file) {
  const server = spawn(bin, ['view', file, '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
  const url = await new Promise((resolve, reject) => {
    let out = '';
    server.stdout.on('data', (d) => {
      out += d;
      const m = /^(http:\/\/127\.0\.0\.1:\d+\/\?src=\S+)$/m.exec(out);
      if (m) resolve(m[1]);
    });
    server.on('exit', (code) => reject(new Error(`stereotoon view exited with ${code}`)));
    setTimeout(() => reject(new Error('stereotoon view printed no URL within 20 s')), 20000);
  });
  return { server, url };
}

export function launchChromium(playwright) {
  return playwright.chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-dev-shm-usage',
           ...(process.env.STEREOTOON_CHROMIUM_FLAGS || '--enable-unsafe-swiftshader').split(' ').filter(Boolean)],
  });
}

// Page helpers: open(query) loads `url&query` and waits for the first frame (throws the
// page's error); shot() a screenshot of the canvas two animation frames after the draw (so
// the compositor shows what was drawn); after(fn) runs fn in the page and waits for a new
// frame. consoleLines collects the page's console.
export function pageHelpers(page, url) {
  const consoleLines = [];
  page.on('console', (m) => consoleLines.push(`${m.type()}: ${m.text()}`));
  page.on('pageerror', (e) => consoleLines.push(`pageerror: ${e.message}`));
  const open = async (query) => {
    await page.goto(`${url}&${query}`);
    await page.waitForFunction(() => window.stereotoon && (window.stereotoon.ready || window.stereotoon.error), null, { timeout: 120000 });
    const err = await page.evaluate(() => window.stereotoon.error);
    if (err) throw new Error(`the page shows an error: ${err}\n${consoleLines.join('\n')}`);
  };
  const settle = () => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const shot = async () => {
    await settle();
    return readPng(await page.locator('#view').screenshot());
  };
  const after = async (fn, arg) => {
    const frames = await page.evaluate(() => window.stereotoon.frames);
    await page.evaluate(fn, arg);
    await page.waitForFunction((n) => window.stereotoon.frames > n, frames);
  };
  return { consoleLines, open, settle, shot, after };
}

// Runs a test's main(), closes the browser and the server it opened (state.browser,
// state.server), removes the work folder (kept with STEREOTOON_KEEP_WEB_TEST=1), prints the
// summary and exits 0 (all passed) or 1. `check(name, ok, detail)` records a result.
export async function runChecks(label, work, state, main, results, check) {
  const t0 = Date.now();
  try {
    await main();
  } catch (e) {
    check(`${label} ran to the end`, false, e.stack || String(e));
  } finally {
    if (state.browser) await state.browser.close().catch(() => {});
    if (state.server) state.server.kill('SIGTERM');
    if (process.env.STEREOTOON_KEEP_WEB_TEST) console.log(`outputs kept in ${work}`);
    else fs.rmSync(work, { recursive: true, force: true });
  }
  const failed = results.filter((r) => !r.ok).length;
  console.log(`${label} took ${((Date.now() - t0) / 1000).toFixed(1)} s after the setup`);
  console.log(`${results.length - failed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
}
