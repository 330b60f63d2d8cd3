// The browser test of the report (issue 5 item 6): Debian's chromium, driven headless by
// playwright-core, opens report.html from disk. Chromium alone exits 0 on a failed request
// or a console error, so both are collected here and fail the test, as do an image that
// does not decode, any resource that is not a data: URI, and a blank screenshot.
//
// Usage: node check_report.mjs REPORT.html SCREENSHOT.png
import { chromium } from 'playwright-core';
import { existsSync, readFileSync, mkdirSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { inflateSync } from 'node:zlib';

const [reportArg, shotArg] = process.argv.slice(2);
if (!reportArg || !shotArg) {
  console.error('usage: node check_report.mjs REPORT.html SCREENSHOT.png');
  process.exit(2);
}
const report = resolve(reportArg);
const shot = resolve(shotArg);
const executablePath = process.env.CHROMIUM || '/usr/bin/chromium';
if (!existsSync(report)) {
  console.error(`FAIL: ${report} does not exist`);
  process.exit(1);
}
if (!existsSync(executablePath)) {
  console.error(`FAIL: ${executablePath} is missing: install Debian's chromium (scripts/install-deps.sh test)`);
  process.exit(1);
}

// The PNG's pixels are not all one colour (decodes 8-bit RGB/RGBA PNGs, as Chromium writes).
function pngColours(buf) {
  if (buf.readUInt32BE(0) !== 0x89504e47) throw new Error('screenshot is not a PNG');
  let off = 8, width = 0, height = 0, type = 0, depth = 0;
  const idat = [];
  while (off < buf.length) {
    const len = buf.readUInt32BE(off);
    const kind = buf.toString('ascii', off + 4, off + 8);
    const data = buf.subarray(off + 8, off + 8 + len);
    if (kind === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      depth = data[8];
      type = data[9];
    } else if (kind === 'IDAT') {
      idat.push(data);
    }
    off += 12 + len;
  }
  if (depth !== 8 || (type !== 2 && type !== 6)) throw new Error(`unexpected PNG format (depth ${depth}, type ${type})`);
  const bpp = type === 6 ? 4 : 3;
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * bpp;
  const prev = Buffer.alloc(stride), cur = Buffer.alloc(stride);
  const colours = new Set();
  let nonWhite = 0;
  for (let y = 0; y < height; ++y) {
    const f = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let i = 0; i < stride; ++i) {
      const a = i >= bpp ? cur[i - bpp] : 0, b = prev[i], c = i >= bpp ? prev[i - bpp] : 0;
      let p = 0;
      if (f === 1) p = a;
      else if (f === 2) p = b;
      else if (f === 3) p = (a + b) >> 1;
      else if (f === 4) {
        const q = a + b - c, pa = Math.abs(q - a), pb = Math.abs(q - b), pc = Math.abs(q - c);
        p = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      cur[i] = (line[i] + p) & 255;
    }
    for (let x = 0; x < width; x += 3) {
      const k = x * bpp;
      const rgb = (cur[k] << 16) | (cur[k + 1] << 8) | cur[k + 2];
      if (colours.size < 5000) colours.add(rgb);
      if (rgb !== 0xffffff) ++nonWhite;
    }
    prev.set(cur);
  }
  return { width, height, colours: colours.size, nonWhite };
}

const failures = [];
const html = readFileSync(report, 'utf8');
// Static check: every src/href/url() of the page is a data: URI or an in-page anchor.
for (const m of html.matchAll(/\b(src|href|poster|data)\s*=\s*"([^"]*)"/gi)) {
  const v = m[2];
  if (!(v.startsWith('data:') || v.startsWith('#'))) failures.push(`static: ${m[1]}="${v.slice(0, 80)}" is not a data: URI`);
}
for (const m of html.matchAll(/url\(\s*['"]?([^'")]*)/gi)) {
  if (!m[1].startsWith('data:')) failures.push(`static: url(${m[1].slice(0, 80)}) is not a data: URI`);
}
if (/<link\b[^>]*rel\s*=\s*"?stylesheet/i.test(html)) failures.push('static: an external stylesheet is linked');
if (/<script\b[^>]*\bsrc\s*=/i.test(html)) failures.push('static: an external script is loaded');

const browser = await chromium.launch({
  executablePath,
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking'],
});
let info = null;
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  page.on('console', (msg) => {
    if (msg.type() === 'error') failures.push(`console error: ${msg.text()}`);
  });
  page.on('pageerror', (err) => failures.push(`page error: ${err.message}`));
  page.on('requestfailed', (req) => failures.push(`failed request: ${req.url().slice(0, 100)} (${req.failure()?.errorText})`));
  page.on('response', (res) => {
    if (res.status() >= 400) failures.push(`HTTP ${res.status()} for ${res.url().slice(0, 100)}`);
  });
  const requests = [];
  page.on('request', (req) => requests.push(req.url()));
  const response = await page.goto(pathToFileURL(report).href, { waitUntil: 'load', timeout: 120000 });
  if (!response || !response.ok()) failures.push(`loading ${report} did not succeed`);
  for (const url of requests) {
    if (!(url.startsWith('data:') || url === pathToFileURL(report).href)) failures.push(`request to ${url.slice(0, 100)}`);
  }

  // The first screen as a designer sees it, then every figure must have decoded.
  mkdirSync(dirname(shot), { recursive: true });
  await page.screenshot({ path: shot, fullPage: false });
  const images = await page.evaluate(async () => {
    document.querySelectorAll('details').forEach((d) => { d.open = true; });
    const out = [];
    for (const img of Array.from(document.images)) {
      try { await img.decode(); } catch (e) { /* reported below */ }
      out.push({ src: img.currentSrc.slice(0, 30), ok: img.complete && img.naturalWidth > 0, w: img.naturalWidth });
    }
    return { out, figures: document.querySelectorAll('figure').length, text: document.body.innerText.length };
  });
  const bad = images.out.filter((i) => !i.ok);
  for (const b of bad.slice(0, 5)) failures.push(`image did not decode: ${b.src}…`);
  if (images.out.length === 0) failures.push('the report has no images');
  for (const i of images.out) {
    if (!i.src.startsWith('data:')) failures.push(`image source is not a data: URI: ${i.src}`);
  }
  info = images;
  info.shot = pngColours(readFileSync(shot));
  if (info.shot.colours < 2) failures.push('the screenshot is blank (one colour)');
  if (info.shot.nonWhite < 1000) failures.push(`the screenshot is nearly blank (${info.shot.nonWhite} sampled pixels not white)`);
} finally {
  await browser.close();
}

if (failures.length) {
  for (const f of failures) console.error(`FAIL: ${f}`);
  process.exit(1);
}
console.log(`ok: ${report}: ${info.out.length} images decoded, ${info.figures} figures, no failed request or console ` +
            `error; screenshot ${shot} (${info.shot.width}x${info.shot.height}, ${info.shot.colours} colours sampled)`);
