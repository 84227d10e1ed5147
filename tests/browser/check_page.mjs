// Real-browser check of a marsadcs report: opens index.html from disk in headless Chromium
// (Chrome DevTools Protocol over --remote-debugging-pipe; Node only, no npm packages) and
// checks that every image loaded (naturalWidth > 0), every video has a source the browser can
// play and has loaded its metadata, and that nothing was logged as an error. Saves a full-page
// screenshot. Prints one JSON line with the findings; exit 0 when all checks pass, 1 when one
// fails, 2 on bad usage or when the browser cannot be driven.
//   node check_page.mjs INDEX.html SCREENSHOT.png [--chromium PATH] [--width PX] [--dark]
// (--width 390 shows the phone layout, --dark the prefers-color-scheme: dark colours).
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

const args = process.argv.slice(2);
const opt = { chromium: '/usr/bin/chromium', width: 1280, dark: false, flip: false, shotHeight: 0, shotScale: 1 };
const pos = [];
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--chromium') opt.chromium = args[++i];
  else if (args[i] === '--width') opt.width = Number(args[++i]);
  else if (args[i] === '--dark') opt.dark = true;
  else if (args[i] === '--flip') opt.flip = true;
  else if (args[i] === '--shot-height') opt.shotHeight = Number(args[++i]);
  else if (args[i] === '--shot-scale') opt.shotScale = Number(args[++i]);
  else pos.push(args[i]);
}
if (pos.length !== 2) {
  console.error('usage: node check_page.mjs INDEX.html SCREENSHOT.png [--chromium PATH] [--width PX]');
  process.exit(2);
}
const [page, shot] = pos;
const profile = mkdtempSync(join(tmpdir(), 'marsadcs-chromium-'));
const browser = spawn(opt.chromium, [
  '--headless', '--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--mute-audio', '--remote-debugging-pipe',
  `--user-data-dir=${profile}`, 'about:blank',
], { stdio: ['ignore', 'ignore', 'pipe', 'pipe', 'pipe'] });
let browserLog = '';
browser.stderr.on('data', (d) => { browserLog += d; });

// CDP over the pipe: JSON messages separated by NUL; fd 3 = to the browser, fd 4 = from it.
const toBrowser = browser.stdio[3], fromBrowser = browser.stdio[4];
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
let nextId = 1, buffer = '';
const pending = new Map(), listeners = [];
fromBrowser.on('data', (chunk) => {
  buffer += chunk.toString('utf8');
  let end;
  while ((end = buffer.indexOf('\0')) >= 0) {
    const msg = JSON.parse(buffer.slice(0, end));
    buffer = buffer.slice(end + 1);
    if (msg.id && pending.has(msg.id)) {
      const { ok, fail } = pending.get(msg.id);
      pending.delete(msg.id);
      msg.error ? fail(new Error(`${msg.error.message} (${JSON.stringify(msg.error.data ?? '')})`)) : ok(msg.result);
    } else {
      for (const l of listeners) l(msg);
    }
  }
});
function send(method, params = {}, sessionId) {
  const id = nextId++;
  toBrowser.write(JSON.stringify({ id, method, params, ...(sessionId ? { sessionId } : {}) }) + '\0');
  return new Promise((ok, fail) => pending.set(id, { ok, fail }));
}

// Every .flip of a compare page: the new image starts hidden (base shown); a real mouse click on
// the button shows the new one, a click on the picture the base again, the slider at 70 blends
// 70 % of the new one in. Returns { flips, flipFailures }.
async function checkFlips(sessionId) {
  const evaluate = async (expression) =>
    (await send('Runtime.evaluate', { expression, returnByValue: true }, sessionId)).result.value;
  const state = (i) => evaluate(`(() => { const f = document.querySelectorAll('.flip')[${i}];
    return { opacity: Number(getComputedStyle(f.querySelector('img.new')).opacity), showing: f.dataset.showing }; })()`);
  const centre = (i, what) => evaluate(`(() => { const e = document.querySelectorAll('.flip')[${i}].querySelector('${what}');
    e.scrollIntoView({ block: 'center' }); const r = e.getBoundingClientRect();
    return { x: r.left + r.width / 2, y: r.top + r.height / 2 }; })()`);
  const click = async ({ x, y }) => {
    for (const type of ['mousePressed', 'mouseReleased'])
      await send('Input.dispatchMouseEvent', { type, x, y, button: 'left', clickCount: 1 }, sessionId);
  };
  const flips = await evaluate(`document.querySelectorAll('.flip').length`);
  const flipFailures = [];
  for (let i = 0; i < flips; ++i) {
    const expect = async (what, opacity, showing) => {
      const s = await state(i);
      if (Math.abs(s.opacity - opacity) > 1e-6 || s.showing !== showing)
        flipFailures.push(`flip ${i}: ${what}: opacity ${s.opacity}, showing ${s.showing}`);
    };
    await expect('at first', 0, 'base');
    await click(await centre(i, 'button'));
    await expect('after a click on the button', 1, 'new');
    await click(await centre(i, '.stack'));
    await expect('after a click on the picture', 0, 'base');
    await evaluate(`(() => { const r = document.querySelectorAll('.flip')[${i}].querySelector('input[type=range]');
      r.value = '70'; r.dispatchEvent(new Event('input')); })()`);
    await expect('slider at 70', 0.7, 'new');
  }
  await evaluate('window.scrollTo(0, 0)');
  return { flips, flipFailures };
}

let finished = false;
async function finish(code, result) {
  if (finished) return;
  finished = true;
  console.log(JSON.stringify(result));
  // Wait for the browser to exit before removing its profile folder.
  const exited = browser.exitCode !== null ? Promise.resolve() : new Promise((r) => browser.once('exit', r));
  browser.kill('SIGKILL');
  await Promise.race([exited, sleep(5000)]);
  try { rmSync(profile, { recursive: true, force: true, maxRetries: 5 }); } catch { /* temp folder */ }
  process.exit(code);
}
const watchdog = setTimeout(() => finish(2, { error: 'timeout after 60 s', browserLog: browserLog.slice(-2000) }), 60000);

try {
  const errors = [];
  const { targetId } = await send('Target.createTarget', { url: 'about:blank' });
  const { sessionId } = await send('Target.attachToTarget', { targetId, flatten: true });
  let loaded = false;
  listeners.push((m) => {
    if (m.sessionId !== sessionId) return;
    if (m.method === 'Page.loadEventFired') loaded = true;
    if (m.method === 'Runtime.exceptionThrown') errors.push('exception: ' + (m.params.exceptionDetails.exception?.description ?? m.params.exceptionDetails.text));
    if (m.method === 'Runtime.consoleAPICalled' && (m.params.type === 'error' || m.params.type === 'assert'))
      errors.push('console: ' + m.params.args.map((a) => a.value ?? a.description).join(' '));
    if (m.method === 'Log.entryAdded' && m.params.entry.level === 'error')
      errors.push(`log: ${m.params.entry.text} ${m.params.entry.url ?? ''}`.trim());
  });
  for (const d of ['Page', 'Runtime', 'Log']) await send(`${d}.enable`, {}, sessionId);
  const mobile = opt.width < 600;
  await send('Emulation.setDeviceMetricsOverride', { width: opt.width, height: 900, deviceScaleFactor: 1, mobile }, sessionId);
  if (opt.dark) await send('Emulation.setEmulatedMedia', { features: [{ name: 'prefers-color-scheme', value: 'dark' }] }, sessionId);
  await send('Page.navigate', { url: pathToFileURL(resolve(page)).href }, sessionId);
  for (let i = 0; i < 300 && !loaded; ++i) await sleep(100);
  if (!loaded) throw new Error('page did not fire its load event within 30 s');
  // Lazy images and video metadata: scroll through the page, then wait for every element.
  const probe = `(async () => {
    const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
        for (let y = 0; y < document.body.scrollHeight; y += 600) { window.scrollTo(0, y); await sleep(20); }
    window.scrollTo(0, 0);
    const imgs = [...document.images];
    imgs.forEach((i) => { i.loading = 'eager'; });
    await Promise.all(imgs.map((i) => i.decode().catch(() => {})));
    const vids = [...document.querySelectorAll('video')];
    await Promise.all(vids.map((v) => v.readyState >= 1 || v.error ? 0 : new Promise((r) => {
      v.addEventListener('loadedmetadata', r, { once: true }); v.addEventListener('error', r, { once: true });
      setTimeout(r, 10000); v.load(); })));
    return {
      title: document.title,
      sections: [...document.querySelectorAll('section[id]')].map((s) => s.id),
      images: imgs.map((i) => ({ src: i.getAttribute('src'), naturalWidth: i.naturalWidth })),
      videos: vids.map((v) => ({
        src: v.currentSrc, readyState: v.readyState, error: v.error ? v.error.code : 0,
        duration: v.duration, width: v.videoWidth, height: v.videoHeight,
        canPlay: [...v.querySelectorAll('source')].map((s) => v.canPlayType(s.type)),
        posterLoaded: v.poster ? true : null })),
      width: document.documentElement.scrollWidth, height: document.documentElement.scrollHeight };
  })()`;
  const r = await send('Runtime.evaluate', { expression: probe, awaitPromise: true, returnByValue: true }, sessionId);
  if (r.exceptionDetails) throw new Error('probe failed: ' + JSON.stringify(r.exceptionDetails));
  const found = r.result.value;
  if (opt.flip) Object.assign(found, await checkFlips(sessionId));
  // Full-page screenshot at the page's own height.
  await send('Emulation.setDeviceMetricsOverride', { width: opt.width, height: Math.min(found.height, 16000), deviceScaleFactor: 1, mobile }, sessionId);
  await sleep(300);
  const clip = opt.shotHeight > 0 || opt.shotScale !== 1
    ? { clip: { x: 0, y: 0, width: opt.width, height: opt.shotHeight || found.height, scale: opt.shotScale } } : {};
  const png = await send('Page.captureScreenshot', { format: 'png', captureBeyondViewport: true, ...clip }, sessionId);
  writeFileSync(shot, Buffer.from(png.data, 'base64'));
  const brokenImages = found.images.filter((i) => !(i.naturalWidth > 0));
  const badVideos = found.videos.filter((v) => v.error || v.readyState < 1 || !v.canPlay.some((c) => c === 'probably' || c === 'maybe') || !(v.width > 0));
  const result = { ...found, errors, brokenImages, badVideos, screenshot: shot };
  clearTimeout(watchdog);
  const flipFailed = opt.flip && (found.flips === 0 || found.flipFailures.length > 0);
  finish(brokenImages.length || badVideos.length || errors.length || flipFailed ? 1 : 0, result);
} catch (e) {
  clearTimeout(watchdog);
  finish(2, { error: String(e.message ?? e), browserLog: browserLog.slice(-2000) });
}
