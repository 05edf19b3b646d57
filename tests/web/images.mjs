// Minimal readers for the browser test: 8-bit non-interlaced PNG (what libpng writes for
// `stereotoon render` and what Chromium's screenshots are) and float32 PFM
// (`render --depth-out`). Pixels come back top row first.
import fs from 'node:fs';
import zlib from 'node:zlib';

export function readPng(bytes) {
  const sig = [137, 80, 78, 71, 13, 10, 26, 10];
  for (let i = 0; i < 8; i++) if (bytes[i] !== sig[i]) throw new Error('not a PNG');
  let off = 8, width = 0, height = 0, depth = 0, type = 0, interlace = 0;
  const idat = [];
  while (off < bytes.length) {
    const len = bytes.readUInt32BE(off);
    const kind = bytes.toString('latin1', off + 4, off + 8);
    const data = bytes.subarray(off + 8, off + 8 + len);
    if (kind === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      depth = data[8];
      type = data[9];
      interlace = data[12];
    } else if (kind === 'IDAT') idat.push(data);
    else if (kind === 'IEND') break;
    off += 12 + len;
  }
  const channels = { 0: 1, 2: 3, 4: 2, 6: 4 }[type];
  if (depth !== 8 || !channels || interlace !== 0)
    throw new Error(`unsupported PNG (depth ${depth}, colour type ${type}, interlace ${interlace})`);
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const out = new Uint8Array(height * stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const cur = out.subarray(y * stride, (y + 1) * stride);
    const prev = y > 0 ? out.subarray((y - 1) * stride, y * stride) : new Uint8Array(stride);
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? cur[x - channels] : 0;
      const b = prev[x];
      const c = x >= channels ? prev[x - channels] : 0;
      let p;
      switch (filter) {
        case 0: p = 0; break;
        case 1: p = a; break;
        case 2: p = b; break;
        case 3: p = (a + b) >> 1; break;
        case 4: {
          const pa = Math.abs(b - c), pb = Math.abs(a - c), pc = Math.abs(a + b - 2 * c);
          p = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
          break;
        }
        default: throw new Error(`bad PNG filter ${filter}`);
      }
      cur[x] = (line[x] + p) & 255;
    }
  }
  return { width, height, channels, data: out };
}

export const readPngFile = (path) => readPng(fs.readFileSync(path));

export function readPfm(path) {
  const bytes = fs.readFileSync(path);
  let off = 0;
  const token = () => {
    while (/\s/.test(String.fromCharCode(bytes[off]))) off++;
    const start = off;
    while (!/\s/.test(String.fromCharCode(bytes[off]))) off++;
    return bytes.toString('latin1', start, off);
  };
  const kind = token(), width = Number(token()), height = Number(token()), scale = Number(token());
  off++; // the single whitespace after the scale
  if (kind !== 'Pf') throw new Error(`${path}: only single-channel PFM is read`);
  const little = scale < 0;
  const out = new Float32Array(width * height);
  for (let y = 0; y < height; y++) // file rows bottom to top
    for (let x = 0; x < width; x++) {
      const o = off + 4 * (y * width + x);
      out[(height - 1 - y) * width + x] = little ? bytes.readFloatLE(o) : bytes.readFloatBE(o);
    }
  return { width, height, data: out };
}

// Toon classes of a pixel: 0 background, 1 bright, 2 dark. A reference render (`render`
// PNG + `--depth-out` PFM): background where depth is 0, dark where red < 172 (dark 89,
// bright 255). A page screenshot on a magenta background (255, 0, 255): background where
// green <= 44.
export const referenceClass = (ref, i) => (ref.depth.data[i] > 0 ? (ref.image.data[3 * i] < 172 ? 2 : 1) : 0);
export const pageClass = (img, i) => {
  const o = i * img.channels;
  return img.data[o + 1] > 44 ? (img.data[o] < 172 ? 2 : 1) : 0;
};

// Agreement of the classes over the pixels either image covers (`a`, `b`: functions of the
// pixel index), with the dark shares relative to the first one's object.
export function compareClasses(n, a, b) {
  let union = 0, agree = 0, aDark = 0, bDark = 0, aObj = 0;
  for (let i = 0; i < n; i++) {
    const r = a(i), p = b(i);
    if (r === 0 && p === 0) continue;
    union++;
    if (r === p) agree++;
    if (r) aObj++;
    if (r === 2) aDark++;
    if (p === 2) bDark++;
  }
  return { agreement: union ? agree / union : 0, union, refDark: aDark / Math.max(aObj, 1), pageDark: bDark / Math.max(aObj, 1) };
}

// A page screenshot against a reference render of the same size.
export const compareMono = (img, ref) =>
  compareClasses(img.width * img.height, (i) => referenceClass(ref, i), (i) => pageClass(img, i));

// Line pixels are black (< 40 in every channel) in both images.
export function compareLines(img, refImg) {
  const W = img.width, H = img.height;
  const isLine = (d, ch, i) => d[i * ch] < 40 && d[i * ch + 1] < 40 && d[i * ch + 2] < 40;
  const near = (d, ch, x, y) => {
    for (let dy = -1; dy <= 1; dy++)
      for (let dx = -1; dx <= 1; dx++) {
        const xx = x + dx, yy = y + dy;
        if (xx >= 0 && yy >= 0 && xx < W && yy < H && isLine(d, ch, yy * W + xx)) return true;
      }
    return false;
  };
  let refCount = 0, pageCount = 0, found = 0, justified = 0;
  for (let y = 0; y < H; y++)
    for (let x = 0; x < W; x++) {
      const i = y * W + x;
      if (isLine(refImg.data, 3, i)) { refCount++; if (near(img.data, img.channels, x, y)) found++; }
      if (isLine(img.data, img.channels, i)) { pageCount++; if (near(refImg.data, 3, x, y)) justified++; }
    }
  return { refCount, pageCount, recall: refCount ? found / refCount : 1, precision: pageCount ? justified / pageCount : 1 };
}
