// Shows that check_report.mjs catches what headless Chromium alone lets pass with exit 0:
// a missing image (failed request), a console error, a page with no figures, a blank page.
//
// Usage: node self_test.mjs WORK_DIR
import { spawnSync } from 'node:child_process';
import { mkdirSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const work = process.argv[2];
if (!work) {
  console.error('usage: node self_test.mjs WORK_DIR');
  process.exit(2);
}
mkdirSync(work, { recursive: true });

// A 2×1 PNG (one black, one white pixel), so that pages with a valid data: image exist.
const dot = 'iVBORw0KGgoAAAANSUhEUgAAAAIAAAABCAIAAAB7QOjdAAAAEUlEQVR4nGNgYGD4//8/AwMAD/4C/hJBrcsAAAAASUVORK5CYII=';
const text = '<p>' + 'fingerforge report text. '.repeat(200) + '</p>';
const cases = [
  { name: 'missing_image', html: `${text}<img src="figures/none.png">`, expect: /failed request/ },
  { name: 'console_error', html: `${text}<img src="data:image/png;base64,${dot}"><script>console.error('bad')</script>`,
    expect: /console error: bad/ },
  { name: 'no_images', html: text, expect: /no images/ },
  { name: 'blank', html: `<img src="data:image/png;base64,${dot}" style="display:none">`, expect: /blank/ },
];
let failed = 0;
for (const c of cases) {
  const page = join(work, `${c.name}.html`);
  writeFileSync(page, `<!DOCTYPE html><html><head><meta charset="utf-8"></head><body>${c.html}</body></html>\n`);
  const r = spawnSync(process.execPath, [join(here, 'check_report.mjs'), page, join(work, `${c.name}.png`)],
                      { encoding: 'utf8' });
  const out = r.stdout + r.stderr;
  if (r.status !== 1 || !c.expect.test(out)) {
    console.error(`FAIL: ${c.name}: expected exit 1 matching ${c.expect}, got exit ${r.status}:\n${out}`);
    ++failed;
  } else {
    console.log(`ok: ${c.name} is caught`);
  }
}
process.exit(failed ? 1 : 0);
