// The web viewer in a real browser (issue 14, docs/viewer.md "Tests"):
//   node tests/web/browser_test.mjs STEREOTOON_BINARY SOURCE_DIR
// Bakes the default asset (assets/spot.obj + assets/spot_views.json, as scripts/main-job.sh),
// renders reference images with the OSMesa renderer (`stereotoon render`), serves the page
// and the file with `stereotoon view --port 0`, drives Debian's Chromium headless through
// playwright-core (no browser download) and checks:
//  1. mono toon view (keyframe 0, keyframe 1, t = 0.5 interpolated) against the reference's
//     center eye (`render --ipd 1e-9`: the left eye of a rig with no eye distance): object
//     masks and bright/dark classes agree on >= 98% of the pixels either image covers;
//  2. anaglyph against the reference's left and right eyes: red agrees with the left eye,
//     green and blue with the right eye (>= 98%), each better than with the other eye;
//  3. strokes/contours: most reference line pixels have a page line pixel within 1 px;
//  4. the attributes the page decoded equal the file's: counts and min/max against
//     `stereotoon inspect --json`, sampled per-vertex values against @gltf-transform +
//     draco3dgltf (tests/npm), within one quantization step;
//  5. corrupted files (truncated, garbage, bad JSON) show an error message on the page.
// Exit 0 all passed, 1 a check failed, 77 skipped (Chromium or the npm packages missing
// outside CI; with CI=true they are required and their absence fails).
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import { readPngFile, readPfm, compareMono, compareLines } from './images.mjs';
import { requireBrowser, startView, launchChromium, pageHelpers, runChecks } from './browser.mjs';

const [BIN, SRC] = process.argv.slice(2).map((p) => p && path.resolve(p));
const SIZE = 512;
const t0 = Date.now();
const seconds = () => ((Date.now() - t0) / 1000).toFixed(1);

if (!BIN || !SRC) {
  console.error('usage: node browser_test.mjs STEREOTOON_BINARY SOURCE_DIR');
  process.exit(1);
}
const npmDir = path.join(SRC, 'tests/npm');
const playwright = requireBrowser('web browser test', SRC, [path.join(npmDir, 'node_modules/@gltf-transform/core')]);

const results = [];
function check(name, ok, detail) {
  results.push({ name, ok });
  console.log(`${ok ? 'PASS' : 'FAIL'} ${name}${detail ? ': ' + detail : ''}`);
}

const work = fs.mkdtempSync(path.join(os.tmpdir(), 'stereotoon-web-'));
const run = (...args) => execFileSync(BIN, args, { cwd: work, stdio: ['ignore', 'pipe', 'inherit'] }).toString();
const state = { server: null, browser: null };

async function main() {
  // ---- the bake and the reference images ------------------------------------------------
  const glb = path.join(work, 'spot.glb');
  run('bake', path.join(SRC, 'assets/spot.obj'), '--views', path.join(SRC, 'assets/spot_views.json'), '-o', glb, '-q');
  console.log(`baked in ${seconds()} s`);
  const inspect = JSON.parse(run('inspect', glb, '--json'));
  const ref = (name, ...args) => {
    run('render', glb, '-o', path.join(work, `${name}.png`), '--size', `${SIZE}x${SIZE}`,
        '--depth-out', path.join(work, `${name}.pfm`), ...args);
    return { image: readPngFile(path.join(work, `${name}.png`)), depth: readPfm(path.join(work, `${name}.pfm`)) };
  };
  const refs = {
    mono_k0: ref('mono_k0', '--mode', 'left', '--ipd', '1e-9', '--lines', 'off', '--keyframe', '0'),
    mono_k1: ref('mono_k1', '--mode', 'left', '--ipd', '1e-9', '--lines', 'off', '--keyframe', '1'),
    mono_t05: ref('mono_t05', '--mode', 'left', '--ipd', '1e-9', '--lines', 'off', '--time', '0.5'),
    left_k0: ref('left_k0', '--mode', 'left', '--lines', 'off', '--keyframe', '0'),
    right_k0: ref('right_k0', '--mode', 'right', '--lines', 'off', '--keyframe', '0'),
    lines_k0: ref('lines_k0', '--mode', 'left', '--ipd', '1e-9', '--lines', 'on', '--keyframe', '0'),
    initial_k0: ref('initial_k0', '--mode', 'left', '--ipd', '1e-9', '--lines', 'off', '--keyframe', '0',
                    '--light', 'initial', '--no-offsets'),
  };
  console.log(`reference renders done at ${seconds()} s`);

  // ---- the server -------------------------------------------------------------------------
  let url;
  ({ server: state.server, url } = await startView(BIN, glb));
  check('view prints a loopback URL', url.startsWith('http://127.0.0.1:'), url);

  // ---- the browser ------------------------------------------------------------------------
  const launched = Date.now();
  const browser = (state.browser = await launchChromium(playwright));
  const context = await browser.newContext({ viewport: { width: 1500, height: 800 }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  const { consoleLines, open, shot, after } = pageHelpers(page, url);
  const external = [];
  page.on('request', (r) => { if (!r.url().startsWith(new URL(url).origin) && !r.url().startsWith('blob:') && !r.url().startsWith('data:')) external.push(r.url()); });

  // 1. Mono toon view on a magenta background (so bright is told from background).
  await open(`mode=mono&size=${SIZE}&lines=off&keyframe=0&bg=ff00ff`);
  console.log(`first frame ${((Date.now() - launched) / 1000).toFixed(1)} s after the browser launch`);
  const monoCases = [['keyframe 0', 'mono_k0', (s) => s.setKeyframe(0)],
                     ['keyframe 1', 'mono_k1', (s) => s.setKeyframe(1)],
                     ['t = 0.5 (interpolated)', 'mono_t05', (s) => s.setTime(0.5)],
                     ['keyframe 0, initial light, no offsets', 'initial_k0',
                      (s) => s.set({ keyframe: 0, light: 'initial', offsets: false })]];
  for (const [label, key, fn] of monoCases) {
    await after(`(${fn.toString()})(window.stereotoon)`);
    const img = await shot();
    fs.writeFileSync(path.join(work, `page_${key}.png`), await page.locator('#view').screenshot());
    const m = compareMono(img, refs[key]);
    check(`mono ${label}: bright/dark/background agree`, m.agreement >= 0.98,
          `${(100 * m.agreement).toFixed(2)}% of ${m.union} object pixels (reference dark ${(100 * m.refDark).toFixed(1)}%, page dark ${(100 * m.pageDark).toFixed(1)}%)`);
  }

  // 3. Lines (keyframe 0): the page's black line pixels against the reference's.
  await after("window.stereotoon.set({ keyframe: 0, light: 'baked', offsets: true, lines: true })");
  const lineShot = await shot();
  const lm = compareLines(lineShot, refs.lines_k0.image);
  check('lines: reference line pixels matched within 1 px', lm.recall >= 0.9 && lm.precision >= 0.9,
        `recall ${(100 * lm.recall).toFixed(1)}%, precision ${(100 * lm.precision).toFixed(1)}% of ${lm.refCount} / ${lm.pageCount} line pixels`);

  // 2. Anaglyph (white background, as the reference).
  await open(`mode=anaglyph&size=${SIZE}&lines=off&keyframe=0`);
  const ana = await shot();
  fs.writeFileSync(path.join(work, 'page_anaglyph_k0.png'), await page.locator('#view').screenshot());
  const L = refs.left_k0, R = refs.right_k0;
  const redL = channelAgreement(ana, 0, L), redR = channelAgreement(ana, 0, R);
  const greenR = channelAgreement(ana, 1, R), greenL = channelAgreement(ana, 1, L);
  const blueR = channelAgreement(ana, 2, R);
  check('anaglyph red = left eye', redL >= 0.98 && redL > redR, `left ${(100 * redL).toFixed(2)}%, right ${(100 * redR).toFixed(2)}%`);
  check('anaglyph green/blue = right eye', greenR >= 0.98 && blueR >= 0.98 && greenR > greenL,
        `green: right ${(100 * greenR).toFixed(2)}%, left ${(100 * greenL).toFixed(2)}%; blue: right ${(100 * blueR).toFixed(2)}%`);

  // Side by side: a 2W x H canvas holds the two W x H eyes, as `render --mode sbs`.
  await open(`mode=sbs&size=${2 * SIZE}x${SIZE}&lines=off&keyframe=0`);
  const sbs = await shot();
  const half = (img, x0) => {
    const out = { width: SIZE, height: SIZE, channels: img.channels, data: new Uint8Array(SIZE * SIZE * img.channels) };
    for (let y = 0; y < SIZE; y++)
      out.data.set(img.data.subarray((y * img.width + x0) * img.channels, (y * img.width + x0 + SIZE) * img.channels), y * SIZE * img.channels);
    return out;
  };
  const sbsL = channelAgreement(half(sbs, 0), 0, L), sbsR = channelAgreement(half(sbs, SIZE), 0, R);
  check('side by side: left half = left eye, right half = right eye', sbs.width === 2 * SIZE && sbsL >= 0.98 && sbsR >= 0.98,
        `${sbs.width}x${sbs.height}; left ${(100 * sbsL).toFixed(2)}%, right ${(100 * sbsR).toFixed(2)}%`);

  // 4. Attributes.
  const pageAttrs = await page.evaluate(() => window.stereotoon.attributes);
  const root = await page.evaluate(() => window.stereotoon.file.root);
  const count = inspect.vertices;
  const indices = Array.from({ length: 64 }, (_, i) => Math.floor((i * (count - 1)) / 63));
  const decoded = await decodeWithGltfTransform(glb);
  let attrOk = true;
  const notes = [];
  for (const want of inspect.attributes) {
    const got = pageAttrs[want.name];
    if (!got) { attrOk = false; notes.push(`${want.name} missing in the page`); continue; }
    const bits = root.quantization_bits[want.name];
    const range = Math.max(...want.max.map((v, c) => v - want.min[c]));
    const tol = want.name === 'NORMAL' ? 4 / 4095 : bits > 0 ? range / (2 ** bits - 1) + 1e-6 * Math.max(range, 1) : 1e-6;
    let worst = 0;
    if (got.count !== want.count) { attrOk = false; notes.push(`${want.name}: count ${got.count} != ${want.count}`); }
    for (let c = 0; c < got.itemSize; c++)
      worst = Math.max(worst, Math.abs(got.min[c] - want.min[c]), Math.abs(got.max[c] - want.max[c]));
    const samples = await page.evaluate(([n, idx]) => window.stereotoon.sample(n, idx), [want.name, indices]);
    const ref = decoded[want.name];
    for (const [j, i] of indices.entries())
      for (let c = 0; c < got.itemSize; c++) worst = Math.max(worst, Math.abs(samples[j][c] - ref.array[i * ref.size + c]));
    if (!(worst <= tol)) { attrOk = false; notes.push(`${want.name}: max |diff| ${worst} > ${tol}`); }
    notes.push(`${want.name}→${got.threeName} ${worst.toExponential(1)}`);
  }
  check(`attributes match the file (${inspect.attributes.length} attributes, ${indices.length} vertices sampled)`, attrOk, notes.join(', '));

  const consoleErrors = consoleLines.filter((l) => l.startsWith('error:') || l.startsWith('pageerror:'));
  check('no console errors while viewing the default asset', consoleErrors.length === 0, consoleErrors.slice(0, 3).join(' | '));

  // 5. Corrupted files through the file picker: an error message, not a blank canvas.
  const good = fs.readFileSync(glb);
  const json = good.readUInt32LE(12);
  const corrupt = {
    truncated: good.subarray(0, Math.floor(good.length / 2)),
    garbage: Buffer.from(Array.from({ length: 4096 }, (_, i) => (i * 2654435761) >>> 24)),
    'bad JSON': Buffer.concat([good.subarray(0, 20), Buffer.from('{'.repeat(Math.min(json, 64))), good.subarray(20 + Math.min(json, 64))]),
    'Draco stream zeroed': zeroDraco(good),
  };
  for (const [label, bytes] of Object.entries(corrupt)) {
    const name = `${label.replace(/ /g, '_')}.glb`;
    await page.setInputFiles('#file', { name, mimeType: 'model/gltf-binary', buffer: bytes });
    await page.waitForFunction(settled, name, { timeout: 60000 });
    const state = await page.evaluate(() => ({ status: window.stereotoon.status, error: window.stereotoon.error }));
    const visible = await page.locator('#error').isVisible();
    const text = visible ? await page.locator('#error').innerText() : '';
    check(`corrupted file (${label}) shows an error`, state.status === 'error' && visible && text.length > 10 &&
          !text.includes('[object') && text.includes(name), text.slice(0, 160).replace(/\n/g, ' '));
  }
  // A URL that does not exist: the HTTP status on the page.
  await page.goto(`${new URL(url).origin}/?src=/baked/missing.glb`);
  await page.waitForFunction(() => window.stereotoon.error, null, { timeout: 60000 });
  const missing = await page.locator('#error').innerText();
  check('a missing ?src= shows the HTTP error', /HTTP 404/.test(missing), missing.slice(0, 120));

  // Drag and drop of the good file after the errors: the page recovers and draws.
  const srcPath = new URL(url).searchParams.get('src');
  await page.evaluate(async (src) => {
    const bytes = await (await fetch(src)).arrayBuffer();
    const dt = new DataTransfer();
    dt.items.add(new File([bytes], 'dropped.glb', { type: 'model/gltf-binary' }));
    document.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, srcPath);
  await page.waitForFunction(settled, 'dropped.glb', { timeout: 60000 });
  const dropped = await page.evaluate(() => ({ ready: window.stereotoon.ready, name: window.stereotoon.file && window.stereotoon.file.name, error: window.stereotoon.error }));
  check('a dropped file replaces the error by the view', dropped.ready && dropped.name === 'dropped.glb' && !(await page.locator('#error').isVisible()), JSON.stringify(dropped));

  // 5. A textured glTF (issue 21): the enriched Spot loads with its material, and the page
  // shows tone × albedo as the reference renderer does (lib/toon/surface_albedo.h).
  const textured = path.join(SRC, '../shared/assets/textured/spot_textured.glb');
  if (fs.existsSync(textured)) {
    const tglb = path.join(work, 'spot_textured.glb');
    run('bake', textured, '-o', tglb, '-q');
    run('render', tglb, '-o', path.join(work, 'textured.png'), '--size', `${SIZE}x${SIZE}`, '--mode', 'left',
        '--ipd', '1e-9', '--lines', 'off', '--depth-out', path.join(work, 'textured.pfm'));
    const tref = { image: readPngFile(path.join(work, 'textured.png')), depth: readPfm(path.join(work, 'textured.pfm')) };
    await open(`mode=mono&size=${SIZE}&lines=off&keyframe=0&bg=ff00ff`);
    await page.evaluate(async (b64) => {
      const bin = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
      await window.stereotoon.loadBuffer(bin.buffer, 'spot_textured.glb');
    }, fs.readFileSync(tglb).toString('base64'));
    await page.waitForFunction(settled, 'spot_textured.glb', { timeout: 120000 });
    const tfile = await page.evaluate(() => ({ error: window.stereotoon.error, albedo: window.stereotoon.file && window.stereotoon.file.albedo }));
    check('textured glTF: loads with its base colour texture', !tfile.error && tfile.albedo && tfile.albedo.texture === true,
          JSON.stringify(tfile));
    await after('window.stereotoon.set({ keyframe: 0, light: "baked", offsets: true, lines: false })');
    const timg = await shot();
    fs.writeFileSync(path.join(work, 'page_textured.png'), await page.locator('#view').screenshot());
    const t = compareColour(timg, tref);
    check('textured glTF: the page shows the reference colours (tone x albedo)', t.within >= 0.97 && t.darkRef > 0.02,
          `${(100 * t.within).toFixed(2)}% of ${t.count} object pixels within 8/255 per channel; dark texture (< 100) on ${(100 * t.darkRef).toFixed(1)}% of the reference, ${(100 * t.darkPage).toFixed(1)}% of the page`);
  } else {
    console.log('textured glTF: ../shared/assets/textured/spot_textured.glb missing, skipped');
  }
  check('nothing fetched from outside the server', external.length === 0, external.slice(0, 3).join(' '));
}

// Object pixels of the reference (depth > 0) whose page colour is within 8/255 per channel of
// the reference's, and the share of dark pixels (all channels < 100: the texture's patches
// under either tone) in both.
function compareColour(img, ref) {
  let count = 0, within = 0, darkRef = 0, darkPage = 0;
  for (let i = 0; i < SIZE * SIZE; i++) {
    if (!(ref.depth.data[i] > 0)) continue;
    count++;
    const o = i * img.channels;
    let worst = 0, refMax = 0, pageMax = 0;
    for (let c = 0; c < 3; c++) {
      worst = Math.max(worst, Math.abs(img.data[o + c] - ref.image.data[3 * i + c]));
      refMax = Math.max(refMax, ref.image.data[3 * i + c]);
      pageMax = Math.max(pageMax, img.data[o + c]);
    }
    if (worst <= 8) within++;
    if (refMax < 100) darkRef++;
    if (pageMax < 100) darkPage++;
  }
  return { count, within: count ? within / count : 0, darkRef: darkRef / Math.max(count, 1), darkPage: darkPage / Math.max(count, 1) };
}

// In the page: the file `name` was opened (drawn) or refused (its error shown).
function settled(name) {
  const s = window.stereotoon;
  return (s.error && s.error.includes(name)) || (s.ready && s.file && s.file.name === name);
}

// A zeroed Draco payload: the bufferView of the Draco extension filled with zeros.
function zeroDraco(good) {
  const jsonLen = good.readUInt32LE(12);
  const j = JSON.parse(good.toString('utf8', 20, 20 + jsonLen));
  const bv = j.bufferViews[j.meshes[0].primitives[0].extensions.KHR_draco_mesh_compression.bufferView];
  const bin = 20 + jsonLen + 8;
  const out = Buffer.from(good);
  out.fill(0, bin + (bv.byteOffset || 0), bin + (bv.byteOffset || 0) + bv.byteLength);
  return out;
}

// Dark (< 172) in channel c of the page's anaglyph against dark in the eye's reference, over
// the pixels the eye's object covers or the page has dark.
function channelAgreement(img, c, eye) {
  let total = 0, agree = 0;
  for (let i = 0; i < SIZE * SIZE; i++) {
    const refDark = eye.depth.data[i] > 0 && eye.image.data[3 * i] < 172;
    const pageDark = img.data[i * img.channels + c] < 172;
    if (!(eye.depth.data[i] > 0) && !pageDark) continue;
    total++;
    if (refDark === pageDark) agree++;
  }
  return total ? agree / total : 0;
}

async function decodeWithGltfTransform(file) {
  const req = createRequire(path.join(npmDir, 'package.json'));
  const { NodeIO } = req('@gltf-transform/core');
  const { KHRDracoMeshCompression } = req('@gltf-transform/extensions');
  const draco3d = req('draco3dgltf');
  const io = new NodeIO().registerExtensions([KHRDracoMeshCompression])
    .registerDependencies({ 'draco3d.decoder': await draco3d.createDecoderModule() });
  const doc = await io.read(file);
  const prim = doc.getRoot().listMeshes()[0].listPrimitives()[0];
  const out = {};
  for (const name of prim.listSemantics()) {
    const a = prim.getAttribute(name);
    out[name] = { array: a.getArray(), size: a.getElementSize() };
  }
  return out;
}

await runChecks('browser test', work, state, main, results, check);
