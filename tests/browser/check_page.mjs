// Real-browser check of a marsadcs report: opens index.html from disk in headless Chromium
// (Chrome DevTools Protocol over --remote-debugging-pipe; Node only, no npm packages) and
// checks that every image loaded (naturalWidth > 0), every video has a source the browser can
// play and has loaded its metadata, and that nothing was logged as an error. Saves a full-page
// screenshot. Prints one JSON line with the findings; exit 0 when all checks pass, 1 when one
// fails, 2 on bad usage or when the browser cannot be driven.
//   node check_page.mjs INDEX.html SCREENSHOT.png [--chromium PATH] [--width PX] [--dark]
//        [--timeline CASE --at T --states FILE] [--play CASE --states FILE] [--campaign --states FILE]
//        [--no-js] [--text] [--timing]
//        [--shot-height PX] [--shot-scale F] [--shot-from SELECTOR]
// (--width 390 shows the phone layout, --dark the prefers-color-scheme: dark colours).
// --timeline drives the run report's time control of CASE with real input (drags the slider,
// clicks a plot, follows the first switch link, then opens INDEX.html#CASE&t=T afresh) and writes
// what the page then shows to FILE, one tab-separated line per item (see timelineStates);
// --play presses the time control's play button of CASE at two speeds chosen with the keyboard
// and pauses it, writing the time seen while playing to FILE (see playStates);
// --campaign hovers and clicks a point of the campaign page's scatter plot (see campaignStates).
// --no-js opens the page with JavaScript disabled; --text adds the page's text (innerText);
// --timing adds loadMs, from the navigation to the load event with every time control built.
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

const args = process.argv.slice(2);
const opt = { chromium: '/usr/bin/chromium', width: 1280, dark: false, flip: false, shotHeight: 0, shotScale: 1,
  timeline: '', play: '', at: 0, states: '', campaign: false, noJs: false, text: false, timing: false, shotFrom: '' };
const pos = [];
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--chromium') opt.chromium = args[++i];
  else if (args[i] === '--width') opt.width = Number(args[++i]);
  else if (args[i] === '--dark') opt.dark = true;
  else if (args[i] === '--flip') opt.flip = true;
  else if (args[i] === '--shot-height') opt.shotHeight = Number(args[++i]);
  else if (args[i] === '--shot-scale') opt.shotScale = Number(args[++i]);
  else if (args[i] === '--timeline') opt.timeline = args[++i];
  else if (args[i] === '--at') opt.at = Number(args[++i]);
  else if (args[i] === '--play') opt.play = args[++i];
  else if (args[i] === '--states') opt.states = args[++i];
  else if (args[i] === '--campaign') opt.campaign = true;
  else if (args[i] === '--no-js') opt.noJs = true;
  else if (args[i] === '--text') opt.text = true;
  else if (args[i] === '--timing') opt.timing = true;
  else if (args[i] === '--shot-from') opt.shotFrom = args[++i];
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
    e.scrollIntoView({ block: 'center', behavior: 'instant' }); const r = e.getBoundingClientRect();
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


// Page helpers shared by the interactive checks.
const pageTools = (sessionId) => {
  const evaluate = async (expression) => {
    const r = await send('Runtime.evaluate', { expression, returnByValue: true, awaitPromise: true }, sessionId);
    if (r.exceptionDetails) throw new Error('evaluate failed: ' + JSON.stringify(r.exceptionDetails).slice(0, 500));
    return r.result.value;
  };
  const mouse = async (type, x, y, buttons = 0) =>
    send('Input.dispatchMouseEvent', { type, x, y, button: type === 'mouseMoved' && !buttons ? 'none' : 'left', buttons, clickCount: 1 }, sessionId);
  const click = async ({ x, y }) => { await mouse('mouseMoved', x, y); await mouse('mousePressed', x, y, 1); await mouse('mouseReleased', x, y); };
  const key = async (k, code, vk, text) => {
    await send('Input.dispatchKeyEvent', { type: 'keyDown', key: k, code, windowsVirtualKeyCode: vk, ...(text ? { text } : {}) }, sessionId);
    await send('Input.dispatchKeyEvent', { type: 'keyUp', key: k, code, windowsVirtualKeyCode: vk }, sessionId);
  };
  // Waits for every image (lazy ones made eager) and until no video of the page is seeking, then
  // two animation frames.
  const settle = () => evaluate(`(async () => { const imgs = [...document.images]; imgs.forEach((i) => { i.loading = 'eager'; });
    await Promise.all(imgs.map((i) => i.decode().catch(() => {}))); for (let i = 0; i < 200 && [...document.querySelectorAll('video')].some((v) => v.seeking); ++i)
    await new Promise((r) => setTimeout(r, 20)); await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))); return true; })()`);
  return { evaluate, mouse, click, key, settle };
};

// What the time control of case C shows, as tab-separated lines tagged with the action's name:
//   state NAME TIME SLIDER VIDEO_TIME HASH CONTROL_TOP (the control's time [s]; VIDEO_TIME "none" without a video)
//   cursor NAME SRC X TOP                              (image pixels of the cursor's centre line and top)
//   readout NAME KEY TEXT
// Actions: drag, click, switch, keys (ArrowRight then '.' on the focused slider), fragment;
// and: clicked click SRC IMAGE_X (where the plot was clicked), followed switch T (the link's time),
// scrolled fragment TOP (the control's top in the view right after the page opened at #C&t=T).
async function timelineStates(sessionId, C, at, page) {
  const { evaluate, mouse, click, key, settle } = pageTools(sessionId);
  const lines = [];
  const record = async (name) => {
    await settle();
    const s = await evaluate(`(() => {
      const C = ${JSON.stringify(C)};
      const root = document.querySelector('.tl[data-case="' + C + '"]');
      if (!root) return null;
      const v = document.querySelector('video source[src="' + C + '/' + C + '.mp4"]')?.closest('video');
      const cursors = [...document.querySelectorAll('.tl-cursor')].map((c) => {
        const img = c.parentElement.querySelector('img');
        const r = c.getBoundingClientRect(), ir = img.getBoundingClientRect(), k = img.naturalWidth / img.clientWidth;
        return { src: img.getAttribute('src'), x: (r.left + r.width / 2 - ir.left - img.clientLeft) * k,
                 top: (r.top - ir.top - img.clientTop) * img.naturalHeight / img.clientHeight };
      }).filter((c) => c.src.startsWith(C + '/'));
      const readout = [...root.querySelectorAll('dd')].map((d) => [d.className.replace('tl-v-', ''), d.textContent]);
      return { t: root.dataset.t, slider: root.querySelector('.tl-slider').value, video: v ? v.currentTime : 'none', hash: location.hash,
               top: root.getBoundingClientRect().top, cursors, readout };
    })()`);
    if (!s) throw new Error('no time control for ' + C);
    lines.push(['state', name, s.t, s.slider, s.video, s.hash || '-', s.top].join('\t'));
    for (const c of s.cursors) lines.push(['cursor', name, c.src, c.x, c.top].join('\t'));
    for (const [k, t] of s.readout) lines.push(['readout', name, k, t].join('\t'));
  };
  await evaluate(`(() => { document.querySelectorAll('details').forEach((d) => { d.open = true; }); return true; })()`);
  // Drag the slider's thumb from 30 % to 62 % of the track with the mouse.
  const box = await evaluate(`(() => { const s = document.querySelector('.tl[data-case="${C}"] .tl-slider');
    s.scrollIntoView({ block: 'center', behavior: 'instant' }); const r = s.getBoundingClientRect(); return { x: r.left, y: r.top + r.height / 2, w: r.width }; })()`);
  await mouse('mouseMoved', box.x + 0.3 * box.w, box.y);
  await mouse('mousePressed', box.x + 0.3 * box.w, box.y, 1);
  for (const f of [0.4, 0.5, 0.62]) await mouse('mouseMoved', box.x + f * box.w, box.y, 1);
  await mouse('mouseReleased', box.x + 0.62 * box.w, box.y);
  await record('drag');
  // Click the sigma_BN plot at 40 % of its width, half its height.
  const plot = await evaluate(`(() => { const img = document.querySelector('img[src="${C}/plots/sigma_BN.png"]');
    img.scrollIntoView({ block: 'center', behavior: 'instant' }); const r = img.getBoundingClientRect();
    const x = Math.round(r.left + 0.4 * r.width), y = Math.round(r.top + 0.5 * r.height);  // MouseEvent.clientX is whole pixels
    return { x, y, imageX: (x - r.left - img.clientLeft) * img.naturalWidth / img.clientWidth }; })()`);
  await click(plot);
  lines.push(['clicked', 'click', `${C}/plots/sigma_BN.png`, plot.imageX].join('\t'));
  await record('click');
  // Follow the first mode-switch link.
  const link = await evaluate(`(() => { const a = document.querySelector('.tl[data-case="${C}"] a.tl-switch');
    if (!a) return null; a.scrollIntoView({ block: 'center', behavior: 'instant' }); const r = a.getBoundingClientRect();
    return { x: r.left + r.width / 2, y: r.top + r.height / 2, t: a.dataset.t }; })()`);
  if (link) {
    await click(link);
    lines.push(['followed', 'switch', link.t].join('\t'));
    await record('switch');
  }
  // Keyboard only: the slider focused, one ArrowRight (a slider step), then '.' (one frame).
  await evaluate(`(() => { document.querySelector('.tl[data-case="${C}"] .tl-slider').focus(); return true; })()`);
  await key('ArrowRight', 'ArrowRight', 39);
  await key('.', 'Period', 190, '.');
  await record('keys');
  // Open the page afresh at #C&t=at.
  let loaded = false;
  listeners.push((m) => { if (m.sessionId === sessionId && m.method === 'Page.loadEventFired') loaded = true; });
  await send('Page.navigate', { url: 'about:blank' }, sessionId);
  await sleep(200);
  loaded = false;
  await send('Page.navigate', { url: pathToFileURL(resolve(page)).href + `#${C}&t=${at}` }, sessionId);
  for (let i = 0; i < 300 && !loaded; ++i) await sleep(50);
  // The load event may be about:blank's arriving late (under load): wait for the report's own
  // time control too (bounded; an evaluation in a context being replaced just tries again).
  for (let i = 0; i < 300; ++i) {
    let there = false;
    try { there = await evaluate(`!!document.querySelector('.tl[data-case="${C}"]')`); } catch (e) { there = false; }
    if (there) break;
    await sleep(50);
  }
  await evaluate(`(async () => { const v = document.querySelector('video source[src="${C}/${C}.mp4"]')?.closest('video');
    for (let i = 0; v && i < 250 && v.readyState < 1; ++i) await new Promise((r) => setTimeout(r, 20)); return true; })()`);
  lines.push(['scrolled', 'fragment', await evaluate(`document.querySelector('.tl[data-case="${C}"]').getBoundingClientRect().top`)].join('\t'));
  await evaluate(`(() => { document.querySelectorAll('details').forEach((d) => { d.open = true; }); return true; })()`);
  await record('fragment');
  return lines;
}

// Play and pause of case C's time control with real input: the speed menu focused and moved with
// the arrow keys (from 1x: two up to 0.25x, then three down to 2x), the play button clicked with
// the mouse. Lines:
//   speed NAME VALUE                 (the menu's value after the keys)
//   play NAME WALL_MS TIME PLAYING   (sampled in the page every 100 ms for 1.2 s after the click)
//   paused NAME TIME_AT_PAUSE TIME_700MS_LATER VIDEO_PAUSED BUTTON_LABEL
async function playStates(sessionId, C) {
  const { evaluate, click, key, settle } = pageTools(sessionId);
  const lines = [];
  const tl = `document.querySelector('.tl[data-case="${C}"]')`;
  await evaluate(`(() => { document.querySelectorAll('details').forEach((d) => { d.open = true; }); return true; })()`);
  // Clicks the play button until its label turns to `after` (images still loading above it may
  // move it between the look-up and the click): three clicks at most.
  const press = async (after) => {
    for (let attempt = 0; attempt < 3; ++attempt) {
      await settle();
      const at = await evaluate(`(async () => { const b = ${tl}.querySelector('.tl-play');
        b.scrollIntoView({ block: 'center', behavior: 'instant' });
        await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
        const r = b.getBoundingClientRect(); return { x: r.left + r.width / 2, y: r.top + r.height / 2 }; })()`);
      await click(at);
      if (await evaluate(`${tl}.querySelector('.tl-play').getAttribute('aria-label')`) === after) return;
    }
    throw new Error(`the play button did not turn to ${after} after three clicks`);
  };
  const run = async (name, arrow, presses) => {
    await evaluate(`(() => { ${tl}.querySelector('.tl-speed').focus(); return true; })()`);
    for (let i = 0; i < presses; ++i) await key(arrow, arrow, arrow === 'ArrowUp' ? 38 : 40);
    lines.push(['speed', name, await evaluate(`${tl}.querySelector('.tl-speed').value`)].join('\t'));
    await press('Pause');
    const samples = await evaluate(`(async () => { const root = ${tl}, out = [];
      for (let i = 0; i <= 12; ++i) {
        out.push([performance.now(), Number(root.dataset.t), root.querySelector('.tl-play').getAttribute('aria-label') === 'Pause' ? 1 : 0]);
        await new Promise((r) => setTimeout(r, 100));
      }
      return out; })()`);
    for (const [ms, t, playing] of samples) lines.push(['play', name, ms, t, playing].join('\t'));
    await press('Play');
    const t1 = await evaluate(`${tl}.dataset.t`);
    await sleep(700);
    const after = await evaluate(`(() => { const v = document.querySelector('video source[src="${C}/${C}.mp4"]')?.closest('video');
      return { t: ${tl}.dataset.t, paused: v ? v.paused : 'none', label: ${tl}.querySelector('.tl-play').getAttribute('aria-label') }; })()`);
    lines.push(['paused', name, t1, after.t, after.paused, after.label].join('\t'));
  };
  await run('slow', 'ArrowUp', 2);
  await run('fast', 'ArrowDown', 3);
  return lines;
}

// The campaign page's scatter plot: hover over the first worst run's point (else the first), then click it.
//   hover POINT_X POINT_Y TIP_TEXT ; pick TEXT ; command TEXT ; folder HREF|-
async function campaignStates(sessionId) {
  const { evaluate, mouse, click, settle } = pageTools(sessionId);
  const lines = [];
  const target = await evaluate(`(() => { const d = window.marsadcsCampaign; if (!d) return null;
    const img = document.querySelector('img[src="' + d.scatter.png + '"]'); img.scrollIntoView({ block: 'center', behavior: 'instant' });
    const r = img.getBoundingClientRect(), k = img.clientWidth / img.naturalWidth;
    const p = d.scatter.geometry.panels[0], q = d.points.find((x) => x.folder) || d.points[0];
    const px = (a, v) => a.px_lo + (a.scale === 'log10' ? (Math.log10(v) - Math.log10(a.lo)) / (Math.log10(a.hi) - Math.log10(a.lo)) : (v - a.lo) / (a.hi - a.lo)) * (a.px_hi - a.px_lo);
    return { x: r.left + img.clientLeft + px(p.x, q.x[0]) * k, y: r.top + img.clientTop + px(p.y, q.y) * k, run: q.run }; })()`);
  if (!target) throw new Error('no campaign data on the page');
  await mouse('mouseMoved', target.x, target.y);
  await settle();
  lines.push(['hover', target.run, await evaluate(`document.querySelector('.mc-tip').hidden ? '(hidden)' : document.querySelector('.mc-tip').textContent`)].join('\t'));
  // The pick box appears after the click's handler ran: poll for it (a loaded machine may be
  // slower than settle()), clicking again after 2 s without it, three clicks at most.
  let pick = null;
  for (let attempt = 0; attempt < 3 && !pick; ++attempt) {
    await click(target);
    await settle();
    for (let i = 0; i < 20 && !pick; ++i) {
      pick = await evaluate(`(() => { const p = document.querySelector('.mc-pick'); if (!p) return null; const a = p.querySelector('a.mc-folder');
        return { text: p.textContent, command: p.querySelector('code')?.textContent ?? '', folder: a ? a.getAttribute('href') : '-' }; })()`);
      if (!pick) await sleep(100);
    }
  }
  if (!pick) throw new Error('no .mc-pick box after three clicks on the scatter point');
  lines.push(['pick', pick.text].join('\t'), ['command', pick.command].join('\t'), ['folder', pick.folder].join('\t'));
  return lines;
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
  if (opt.noJs) await send('Emulation.setScriptExecutionDisabled', { value: true }, sessionId);
  const mobile = opt.width < 600;
  await send('Emulation.setDeviceMetricsOverride', { width: opt.width, height: 900, deviceScaleFactor: 1, mobile }, sessionId);
  if (opt.dark) await send('Emulation.setEmulatedMedia', { features: [{ name: 'prefers-color-scheme', value: 'dark' }] }, sessionId);
  const navigated = performance.now();
  await send('Page.navigate', { url: pathToFileURL(resolve(page)).href }, sessionId);
  for (let i = 0; i < 3000 && !loaded; ++i) await sleep(10);
  if (!loaded) throw new Error('page did not fire its load event within 30 s');
  const loadMs = performance.now() - navigated;
  if (opt.noJs) {
    // Scripts off: no timers run, so no probe; the page's text only.
    const text = (await send('Runtime.evaluate', { expression: 'document.body.innerText', returnByValue: true }, sessionId)).result.value;
    clearTimeout(watchdog);
    await finish(errors.length ? 1 : 0, { text, errors });  // exits the process
  }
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
  if (opt.timing) found.loadMs = loadMs;
  if (opt.text) found.text = (await send('Runtime.evaluate', { expression: 'document.body.innerText', returnByValue: true }, sessionId)).result.value;
  if (opt.flip) Object.assign(found, await checkFlips(sessionId));
  if (opt.timeline) writeFileSync(opt.states, (await timelineStates(sessionId, opt.timeline, opt.at, page)).join('\n') + '\n');
  if (opt.play) writeFileSync(opt.states, (await playStates(sessionId, opt.play)).join('\n') + '\n');
  if (opt.campaign) writeFileSync(opt.states, (await campaignStates(sessionId)).join('\n') + '\n');
  // Full-page screenshot at the page's own height.
  await send('Emulation.setDeviceMetricsOverride', { width: opt.width, height: Math.min(found.height, 16000), deviceScaleFactor: 1, mobile }, sessionId);
  await sleep(300);
  // --shot-from SELECTOR: the shot starts at that element's top (e.g. a time control).
  const shotTop = opt.shotFrom ? (await send('Runtime.evaluate', { expression:
    `document.querySelector(${JSON.stringify(opt.shotFrom)}).getBoundingClientRect().top + window.scrollY - 8`, returnByValue: true }, sessionId)).result.value : 0;
  const clip = opt.shotHeight > 0 || opt.shotScale !== 1 || opt.shotFrom
    ? { clip: { x: 0, y: shotTop, width: opt.width, height: opt.shotHeight || found.height - shotTop, scale: opt.shotScale } } : {};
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
