// The web viewer plays an animated bake (issue 22, docs/animation.md "Web viewer"):
//   node tests/web/anim_browser_test.mjs STEREOTOON_BINARY SOURCE_DIR
// Writes the skinned Spot (scripts/anim-preview.py --asset: two joints, the head nods 30°
// over 1 s), bakes it at 256² with three "Nod" keyframes (0, 0.5, 1 s), renders reference
// center-eye images with the OSMesa renderer (`render --time t --ipd 1e-9`), serves the bake
// with `stereotoon view` and drives Debian's Chromium through playwright-core:
//  1. mid-animation frames (t = 0.25 and 0.8, between keyframes: pose by three's
//     AnimationMixer + skinning in the toon shader, offsets and threshold blended by time)
//     and a keyframe (t = 0.5): bright/dark/background agree with `render --time t` on
//     >= 98% of the pixels either image covers, and better than with the reference of
//     another pose (the check can tell poses apart);
//  2. playback: play() advances the time slider with the clock, the frame's pose follows it;
//  3. the same skin split over two JOINTS_n/WEIGHTS_n sets poses like the reference;
//  4. AnimatedMorphCube: morph targets and a node transform.
// Exit 0 passed, 1 a check failed, 77 skipped (Chromium or web/node_modules missing outside
// CI; with CI=true they are required).
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { readPngFile, readPfm, compareMono, compareClasses, referenceClass, compareLines } from './images.mjs';
import { requireBrowser, startView, launchChromium, pageHelpers, runChecks } from './browser.mjs';

const [BIN, SRC] = process.argv.slice(2).map((p) => p && path.resolve(p));
const SIZE = 256;
if (!BIN || !SRC) {
  console.error('usage: node anim_browser_test.mjs STEREOTOON_BINARY SOURCE_DIR');
  process.exit(1);
}
const playwright = requireBrowser('web animation test', SRC);
const t0 = Date.now();
const seconds = () => ((Date.now() - t0) / 1000).toFixed(1);
const results = [];
function check(name, ok, detail) {
  results.push({ name, ok });
  console.log(`${ok ? 'PASS' : 'FAIL'} ${name}${detail ? ': ' + detail : ''}`);
}
const pct = (x) => `${(100 * x).toFixed(2)}%`;

const work = fs.mkdtempSync(path.join(os.tmpdir(), 'stereotoon-web-anim-'));
const run = (...args) => execFileSync(BIN, args, { cwd: work, stdio: ['ignore', 'pipe', 'inherit'] }).toString();
const state = { server: null, browser: null };

// The center-eye reference of bake `glb` at time t (`render --ipd 1e-9`, lines off) as
// work/NAME.png + .pfm.
function reference(glb, name, t) {
  run('render', glb, '-o', path.join(work, `${name}.png`), '--size', `${SIZE}x${SIZE}`, '--mode', 'left',
      '--ipd', '1e-9', '--lines', 'off', '--time', String(t), '--depth-out', path.join(work, `${name}.pfm`));
  return { image: readPngFile(path.join(work, `${name}.png`)), depth: readPfm(path.join(work, `${name}.pfm`)) };
}

// Opens a baked file in the page (window.stereotoon.loadBuffer); what the page then reports.
async function loadInPage(page, glb) {
  await page.evaluate(async ([b64, name]) => {
    const bin = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
    await window.stereotoon.loadBuffer(bin.buffer, name);
  }, [fs.readFileSync(glb).toString('base64'), path.basename(glb)]);
  return page.evaluate(() => ({ error: window.stereotoon.error, animation: window.stereotoon.animation }));
}

async function main() {
  const asset = path.join(work, 'spot_nod.glb');
  execFileSync('python3', [path.join(SRC, 'scripts/anim-preview.py'), '--asset', asset], { stdio: 'inherit' });
  fs.writeFileSync(path.join(work, 'nod.json'), JSON.stringify({
    camera: { eye: [3.0, 0.4, 0.6], target: [0, 0.2, 0.1] },
    keyframes: [0, 0.5, 1].map((time) => ({ time, animation: 'Nod' })),
  }));
  const glb = path.join(work, 'spot_nod.baked.glb');
  run('bake', asset, '--views', path.join(work, 'nod.json'), '-o', glb, '--size', `${SIZE}x${SIZE}`, '-q');
  console.log(`baked in ${seconds()} s`);
  const times = [0, 0.25, 0.5, 0.8];
  const refs = {};
  for (const t of times) refs[t] = reference(glb, `ref_${t}`, t);
  console.log(`reference renders done at ${seconds()} s`);

  let url;
  ({ server: state.server, url } = await startView(BIN, glb));
  const browser = (state.browser = await launchChromium(playwright));
  const context = await browser.newContext({ viewport: { width: 1000, height: 700 }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  const { consoleLines, open, shot, after } = pageHelpers(page, url);
  await open(`mode=mono&size=${SIZE}&lines=off&time=0.25&bg=ff00ff`);
  const info = await page.evaluate(() => ({ animation: window.stereotoon.animation, frame: window.stereotoon.frame }));
  check('the page sees the animation', info.animation && info.animation.clips.length === 1 && info.animation.clips[0] === 'Nod' &&
        info.frame.animation === 0, JSON.stringify(info.animation));

  // 1. Frames against the reference renderer (0.8: nearest keyframe 2, the second interval).
  const other = { 0.25: 0, 0.5: 0.25, 0.8: 0.5 };
  for (const t of [0.25, 0.5, 0.8]) {
    await after((time) => window.stereotoon.setTime(time), t);
    const img = await shot();
    fs.writeFileSync(path.join(work, `page_${t}.png`), await page.locator('#view').screenshot());
    const m = compareMono(img, refs[t]);
    const wrong = compareMono(img, refs[other[t]]);
    const refs2 = compareClasses(SIZE * SIZE, (i) => referenceClass(refs[t], i), (i) => referenceClass(refs[other[t]], i));
    check(`t = ${t}: toon masks agree with render --time ${t}`, m.agreement >= 0.98 && m.agreement > wrong.agreement,
          `${pct(m.agreement)} of ${m.union} pixels (reference dark ${pct(m.refDark)}, page dark ${pct(m.pageDark)}); ` +
          `against render --time ${other[t]}: ${pct(wrong.agreement)} (the two references agree on ${pct(refs2.agreement)})`);
  }

  // Lines at a mid-animation frame: the nearer keyframe's baked strokes and contours (world-
  // space polylines of its pose) over the posed surface, against the reference's.
  run('render', glb, '-o', path.join(work, 'ref_lines.png'), '--size', `${SIZE}x${SIZE}`, '--mode', 'left',
      '--ipd', '1e-9', '--lines', 'on', '--time', '0.4');
  await after(() => window.stereotoon.set({ time: 0.4, keyframe: null, lines: true }));
  const lineShot = await shot();
  const lm = compareLines(lineShot, readPngFile(path.join(work, 'ref_lines.png')));
  check('t = 0.4: baked lines of the nearer pose match render --time 0.4 --lines on within 1 px',
        lm.recall >= 0.9 && lm.precision >= 0.9,
        `recall ${pct(lm.recall)}, precision ${pct(lm.precision)} of ${lm.refCount} / ${lm.pageCount} line pixels`);
  await after(() => window.stereotoon.set({ lines: false }));

  // 2. Playback: the clock moves the time slider and the pose.
  await page.evaluate(() => window.stereotoon.setTime(0.1));
  const before = await page.evaluate(() => window.stereotoon.frames);
  await page.evaluate(() => window.stereotoon.play(true));
  await page.waitForFunction((n) => window.stereotoon.frames > n + 3, before, { timeout: 60000 });
  await page.evaluate(() => window.stereotoon.play(false));
  const played = await page.evaluate(() => ({
    time: window.stereotoon.settings.time, slider: Number(document.getElementById('time').value),
    frameTime: window.stereotoon.frame.time, animation: window.stereotoon.frame.animation,
    playing: window.stereotoon.animation.playing,
  }));
  check('play() advances the time slider with the clock', played.time > 0.1 && Math.abs(played.slider - played.time) < 1e-3 &&
        played.frameTime === played.time && played.animation === 0 && !played.playing, JSON.stringify(played));

  // 3. Two influence sets: the same skin split over JOINTS_0/1, WEIGHTS_0/1 (the head in set
  // 1 only; anim-preview.py --influence-sets 2). three normalises and skins set 0 alone, which
  // would leave the head unposed; the page must pose it as render --time t does (the C++ reads
  // every set), and better than the unposed t = 0 reference.
  const two = path.join(work, 'spot_nod2.glb');
  execFileSync('python3', [path.join(SRC, 'scripts/anim-preview.py'), '--asset', two, '--influence-sets', '2'],
               { stdio: 'inherit' });
  const tglb = path.join(work, 'spot_nod2.baked.glb');
  run('bake', two, '--views', path.join(work, 'nod.json'), '-o', tglb, '--size', `${SIZE}x${SIZE}`, '-q');
  const twoInfo = await loadInPage(page, tglb);
  check('the two-set skinned Spot loads with its clip', !twoInfo.error && twoInfo.animation && twoInfo.animation.clips[0] === 'Nod',
        JSON.stringify(twoInfo));
  for (const t of [0.25, 0.8]) {
    const ref = reference(tglb, `two_${t}`, t);
    await after((time) => window.stereotoon.setTime(time), t);
    const img = await shot();
    fs.writeFileSync(path.join(work, `page_two_${t}.png`), await page.locator('#view').screenshot());
    const m = compareMono(img, ref);
    const unposed = compareMono(img, refs[0]);
    check(`two influence sets, t = ${t}: toon masks agree with render --time ${t}`,
          m.agreement >= 0.98 && m.agreement > unposed.agreement,
          `${pct(m.agreement)} of ${m.union} pixels; against the unposed t = 0 reference ${pct(unposed.agreement)}`);
  }

  // 4. Morph targets and a node transform: assimp-testmodels' AnimatedMorphCube (its node
  // rotates and scales the cube ×100), a rest keyframe then keyframes on the clip "Square":
  // the rest frame (t = 0.25: the plain mesh placed by its node), morph frames between
  // keyframes (t = 1.5, 2.5: three's morph chunks in the toon shader, the node's matrix)
  // against the reference, each closer to its own reference than to another frame's.
  const cube = '/usr/share/assimp/models/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf';
  if (fs.existsSync(cube)) {
    fs.writeFileSync(path.join(work, 'cube.json'), JSON.stringify({
      camera: { eye: [3.0, 2.0, 2.5], target: [0, 0, 0] },
      keyframes: [{ time: 0 }, ...[1, 2, 3].map((time) => ({ time, animation: 'Square' }))],
    }));
    const cglb = path.join(work, 'cube.baked.glb');
    run('bake', cube, '--views', path.join(work, 'cube.json'), '-o', cglb, '--size', `${SIZE}x${SIZE}`, '-q');
    const cubeInfo = await loadInPage(page, cglb);
    check('AnimatedMorphCube loads with its clip', !cubeInfo.error && cubeInfo.animation && cubeInfo.animation.clips[0] === 'Square',
          JSON.stringify(cubeInfo));
    const cubeRef = (t) => reference(cglb, `cube_${t}`, t);
    const cubeRefs = { 0.25: cubeRef(0.25), 1.5: cubeRef(1.5), 2.5: cubeRef(2.5) };
    const cubeOther = { 0.25: 1.5, 1.5: 2.5, 2.5: 1.5 };
    for (const [t, label] of [[0.25, 'rest keyframe, node transform'], [1.5, 'morph targets between keyframes'],
                              [2.5, 'the next interval']]) {
      await after((time) => window.stereotoon.setTime(time), t);
      const img = await shot();
      fs.writeFileSync(path.join(work, `page_cube_${t}.png`), await page.locator('#view').screenshot());
      const m = compareMono(img, cubeRefs[t]);
      const other = compareMono(img, cubeRefs[cubeOther[t]]);
      check(`AnimatedMorphCube t = ${t} (${label}): toon masks agree with render --time ${t}`,
            m.agreement >= 0.98 && m.agreement > other.agreement,
            `${pct(m.agreement)} of ${m.union} pixels; against the other frame's reference ${pct(other.agreement)}`);
    }
  } else {
    console.log(`${cube} missing (assimp-testmodels): the morph case is skipped`);
  }

  const errors = consoleLines.filter((l) => l.startsWith('error:') || l.startsWith('pageerror:'));
  check('no console errors', errors.length === 0, errors.slice(0, 3).join(' | '));
}

await runChecks('web animation test', work, state, main, results, check);
