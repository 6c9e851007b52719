#!/usr/bin/env node
// Loads replay pages in headless Chromium (Debian's /usr/bin/chromium,
// driven by playwright-core from the build tree's node_modules; no browser
// is downloaded) and prints one JSON array, an entry per load: <body>'s
// attributes after the first frame was drawn, the console errors and
// warnings, uncaught page errors, every network request (all blocked), the
// screenshot's path, and for a load with "interact" what clicking a plot and
// playing did. Run by tests/replay/replay_browser_test.cc, which judges it.
//
//   node replay_browser.mjs --modules DIR --chromium PATH --out DIR --loads LOADS.json
//
// LOADS.json: [{"name": "early", "page": "/abs/index.html", "hash": "t=0.2&paused", "interact": false}, ...]
import { createRequire } from 'node:module';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { readFileSync, writeFileSync } from 'node:fs';

const args = {};
for (let i = 2; i + 1 < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
const loads = JSON.parse(readFileSync(args.loads, 'utf8'));
const require = createRequire(join(resolve(args.modules), 'package.json'));
const { chromium } = require('playwright-core');

const browser = await chromium.launch({
  executablePath: args.chromium,
  headless: true,
  // As root; software WebGL (SwiftShader, opted in explicitly); no
  // background traffic; any network request would go to a dead proxy.
  args: ['--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync',
         '--disable-extensions', '--proxy-server=http://127.0.0.1:9', '--hide-scrollbars'],
});
const results = [];
const bodyAttributes = (page) => page.evaluate(() => {
  const o = {};
  for (const a of document.body.attributes) o[a.name] = a.value;
  return o;
});
// Every load in its own context, all at once (each mostly waits on the
// shared GPU process); results in the order of LOADS.json.
async function run({ name, page: file, hash, interact }) {
  const pageUrl = pathToFileURL(resolve(file)).href;
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  const r = { name, hash, console: [], page_errors: [], requests: [] };
  page.on('console', (m) => {
    if (m.type() === 'error' || m.type() === 'warning') r.console.push(`${m.type()}: ${m.text()}`);
  });
  page.on('pageerror', (e) => r.page_errors.push(String(e && e.stack ? e.stack : e)));
  await context.route('**/*', (route) => {
    const url = route.request().url();
    if (url.split('#')[0] === pageUrl) return route.continue();
    r.requests.push(url);
    return route.abort();
  });
  const t0 = Date.now();
  await page.goto(`${pageUrl}#${hash}`, { waitUntil: 'load' });
  try {
    await page.waitForSelector('body[data-replay-ready="true"]', { timeout: 30000 });
  } catch (e) {
    r.wait_error = String(e.message || e).split('\n')[0];
  }
  r.ready_ms = Date.now() - t0;
  r.body = await bodyAttributes(page);
  const dom = await page.content();
  r.dom_bytes = dom.length;
  writeFileSync(join(args.out, `${name}.dom.html`), dom);
  r.screenshot = join(args.out, `${name}.png`);
  await page.screenshot({ path: r.screenshot });
  if (interact) {
    // Click a quarter of the way along the first plot: the page seeks to a
    // quarter of the episode. Then play at 0.25x until time has moved on
    // (software WebGL draws a frame in ~0.1-1 s) and pause with the button.
    const over = await page.locator('.plot .u-over').first().boundingBox();
    const before = r.body['data-probe-t'];
    await page.mouse.click(over.x + over.width / 4, over.y + over.height / 2);
    await page.waitForFunction((t) => document.body.dataset.probeT !== t, before, { timeout: 15000 })
      .catch(() => {});
    r.after_click = await bodyAttributes(page);
    r.after_click.time_label = await page.locator('#time').textContent();
    await page.selectOption('#speed', '0.25');
    await page.click('#play');
    await page.waitForFunction((t) => Number(document.body.dataset.probeT) > t + 0.05,
      Number(r.after_click['data-probe-t']), { timeout: 15000 }).catch(() => {});
    await page.click('#play');
    await page.waitForTimeout(300);
    r.after_play = await bodyAttributes(page);
    r.after_play.time_label = await page.locator('#time').textContent();
    r.after_play.play_label = await page.locator('#play').textContent();
  }
  await context.close();
  return r;
}
try {
  results.push(...(await Promise.all(loads.map(run))));
} finally {
  await browser.close();
}
process.stdout.write(JSON.stringify(results) + '\n');
