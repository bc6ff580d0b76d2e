// The debug viewer in a real headless Chromium against the real fa-server on a loopback port.
// Usage: node viewer_test.mjs --server BIN --weights FILE --maps DIR --out DIR
// Exit 0 when every check passes; screenshots go to --out (test artefacts).
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { chromium } from 'playwright-core';

const args = Object.fromEntries(
  process.argv.slice(2).reduce((acc, a, i, all) => (a.startsWith('--') ? [...acc, [a.slice(2), all[i + 1]]] : acc), []));
for (const k of ['server', 'weights', 'maps', 'out']) {
  if (!args[k]) { console.error(`missing --${k}`); process.exit(2); }
}
fs.mkdirSync(args.out, { recursive: true });

let failures = 0;
function check(ok, what, extra = '') {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}${extra ? ': ' + extra : ''}`);
  if (!ok) failures++;
  return ok;
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

function freePort() {
  return new Promise((resolve, reject) => {
    const s = net.createServer();
    s.on('error', reject);
    s.listen(0, '127.0.0.1', () => { const { port } = s.address(); s.close(() => resolve(port)); });
  });
}

async function startServer() {
  const port = await freePort();
  const proc = spawn(args.server, ['--host', '127.0.0.1', '--port', String(port), '--weights', args.weights,
    '--maps', args.maps, '--threads', '2', '--log-level', 'warn', '--no-access-log'], { stdio: ['ignore', 'inherit', 'inherit'] });
  let exited = false;
  proc.on('exit', () => { exited = true; });
  const base = `http://127.0.0.1:${port}`;
  for (let i = 0; i < 200 && !exited; i++) {
    try { if ((await fetch(`${base}/readyz`)).ok) return { proc, base }; } catch (_) { /* not up yet */ }
    await sleep(50);
  }
  proc.kill('SIGTERM');
  throw new Error('fa-server did not become ready');
}

async function main() {
  const { proc, base } = await startServer();
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'fa-viewer-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.FA_CHROMIUM || '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1280, height: 820 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  const problems = [];
  try {
    const page = context.pages()[0] || await context.newPage();
    page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
    page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
    page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));

    // ---- loads, lists the example maps ----
    const nav = await page.goto(`${base}/`);
    check(nav.ok() && page.url() === `${base}/viewer/`, 'GET / lands on the page', page.url());
    await page.waitForSelector('body[data-ready="true"]', { timeout: 10000 });
    const listed = await page.$$eval('#map option', (os) => os.map((o) => o.value).filter(Boolean));
    const expected = fs.readdirSync(args.maps).filter((f) => /\.(yaml|bt|ot)$/.test(f)).map((f) => f.replace(/\.[^.]+$/, ''));
    check(expected.length >= 5 && expected.every((id) => listed.includes(id)), 'every example map is listed',
      `listed ${listed.join(',')}`);

    // ---- select a map, drag a walk, click the robot: a plan is drawn ----
    const mapId = 'aws_small_house';
    await page.selectOption('#map', mapId);
    await page.waitForFunction((id) => window.__viewer.state.map && window.__viewer.state.map.id === id, mapId);
    const box = await page.locator('#canvas').boundingBox();
    const toPage = async (x, y) => {
      const s = await page.evaluate(([x, y]) => window.__viewer.worldToScreen(x, y), [x, y]);
      return { x: box.x + s.x, y: box.y + s.y };
    };
    // Zoom in on the scene first (wheel at its centre), so the tree is big enough to hover.
    const centre = await toPage(-0.8, 1.0);
    const scaleBefore = await page.evaluate(() => window.__viewer.state.view.scale);
    await page.mouse.move(centre.x, centre.y);
    for (let i = 0; i < 3; i++) { await page.mouse.wheel(0, -300); await sleep(30); }
    const scaleAfter = await page.evaluate(() => window.__viewer.state.view.scale);
    check(scaleAfter > scaleBefore * 2, 'the wheel zooms in', `${scaleBefore.toFixed(1)} -> ${scaleAfter.toFixed(1)} px/m`);

    await page.check('input[name=tool][value=person]');
    const a = await toPage(-3.0, 1.0), b = await toPage(-1.2, 1.0);
    await page.mouse.move(a.x, a.y);
    await page.mouse.down();
    for (let k = 1; k <= 12; k++) await page.mouse.move(a.x + ((b.x - a.x) * k) / 12, a.y + ((b.y - a.y) * k) / 12);
    await page.mouse.up();
    const history = await page.evaluate(() => window.__viewer.state.history);
    check(history.length >= 5, 'the dragged walk became a history', `${history.length} samples`);

    await page.check('input[name=tool][value=robot]');
    const robotAt = await toPage(-0.3, 1.0);
    const planned = page.waitForResponse((r) => r.url().endsWith('/v1/plan') && r.request().method() === 'POST');
    await page.mouse.click(robotAt.x, robotAt.y);
    const response = await planned;
    const sent = response.request().postDataJSON();
    const answer = await response.json();
    check(response.status() === 200 && answer.status === 'ok', 'the click planned', `${response.status()} ${answer.status || JSON.stringify(answer)} ${JSON.stringify(sent)}`);
    check(sent.map && sent.map.id === mapId && sent.human.history.length === history.length, 'the request names the map and the walk');
    check(sent.options.robot_radius === 0.3 && sent.options.safety_margin === 0, 'the footprint options are sent',
      JSON.stringify(sent.options));
    if (response.status() !== 200 || answer.status !== 'ok') throw new Error('no plan to check further');
    await page.waitForFunction((n) => Number(document.getElementById('canvas').dataset.planCount) >= n, 1);

    // Where the click landed in the map frame, computed here from the page's view (centre + scale).
    const view = await page.evaluate(() => ({ ...window.__viewer.state.view, w: canvas.clientWidth, h: canvas.clientHeight }));
    const toScreen = (x, y) => ({ x: (x - view.cx) * view.scale + view.w / 2, y: view.h / 2 - (y - view.cy) * view.scale });
    const clicked = toScreen(sent.robot.x, sent.robot.y);
    check(Math.hypot(clicked.x + box.x - robotAt.x, clicked.y + box.y - robotAt.y) < 1.0,
      'the robot was sent where it was clicked', JSON.stringify(sent.robot));

    // The goal marker where the API put it.
    const want = toScreen(answer.goal.x, answer.goal.y);
    const drawn = await page.$eval('#canvas', (c) => ({ x: Number(c.dataset.goalX), y: Number(c.dataset.goalY) }));
    check(Math.hypot(drawn.x - want.x, drawn.y - want.y) < 0.5, 'the goal marker is at the API goal',
      `drawn ${drawn.x.toFixed(1)},${drawn.y.toFixed(1)} want ${want.x.toFixed(1)},${want.y.toFixed(1)}`);
    const rgb = await page.evaluate(([x, y]) => {
      const c = document.getElementById('canvas');
      const dpr = window.devicePixelRatio || 1;
      return Array.from(c.getContext('2d').getImageData(Math.floor(x * dpr), Math.floor(y * dpr), 1, 1).data);
    }, [want.x, want.y]);
    check(rgb[0] === 0 && rgb[1] === 200 && rgb[2] === 0, 'the canvas is goal-star green at the API goal', rgb.join(','));
    check(await page.locator('#result').innerText().then((t) => t.includes('ok') && t.includes('nodes')), 'the result panel shows the stats');

    // Hover a tree node: visits, value, status.
    const nodes = answer.tree.nodes;
    const deep = nodes.find((n) => n.depth === 2 && n.status === 'ok') || nodes[1];
    const hoverAt = toScreen(deep.robot.x, deep.robot.y);
    await page.mouse.move(box.x + hoverAt.x, box.y + hoverAt.y);
    await page.waitForSelector('#tooltip:not([hidden])', { timeout: 3000 }).catch(() => null);
    const tip = await page.locator('#tooltip').innerText().catch(() => '');
    check(/visits \d+/.test(tip) && /value -?\d/.test(tip) && /(ok|collision|occluded)/.test(tip), 'hovering a node shows visits, value, status', tip.replace(/\n/g, ' | '));
    await page.screenshot({ path: path.join(args.out, 'viewer_plan.png') });

    // ---- free space: the same walk and robot on the white canvas ----
    const freePlanned = page.waitForResponse((r) => r.url().endsWith('/v1/plan') && r.request().method() === 'POST');
    await page.selectOption('#map', '');
    const free = await freePlanned;
    const freeSent = free.request().postDataJSON();
    const freeAnswer = await free.json();
    check(free.status() === 200 && freeAnswer.status === 'ok' && freeSent.map === undefined, 'free space plans without a map');
    await page.waitForFunction((n) => Number(document.getElementById('canvas').dataset.planCount) >= n, 2);
    const freeView = await page.evaluate(() => ({ ...window.__viewer.state.view, w: canvas.clientWidth, h: canvas.clientHeight }));
    const freeGoal = { x: (freeAnswer.goal.x - freeView.cx) * freeView.scale + freeView.w / 2,
                       y: freeView.h / 2 - (freeAnswer.goal.y - freeView.cy) * freeView.scale };
    const freeDrawn = await page.$eval('#canvas', (c) => ({ x: Number(c.dataset.goalX), y: Number(c.dataset.goalY) }));
    check(Math.hypot(freeDrawn.x - freeGoal.x, freeDrawn.y - freeGoal.y) < 0.5, 'free space: the goal marker is at the API goal');
    await page.screenshot({ path: path.join(args.out, 'viewer_free_space.png') });
    const back = page.waitForResponse((r) => r.url().endsWith('/v1/plan') && r.request().method() === 'POST');
    await page.selectOption('#map', mapId);
    check((await back).status() === 200, 'switching back to the map plans again');

    // ---- the robot's footprint and margin, as a robot team would set theirs (one plan for both fields) ----
    await page.uncheck('#auto-plan');
    await page.fill('#opt-robot-radius', '0.45');
    await page.fill('#opt-safety-margin', '0.1');
    const wider = page.waitForResponse((r) => r.url().endsWith('/v1/plan') && r.request().method() === 'POST');
    await page.click('#plan');
    const widerRes = await wider;
    const widerSent = widerRes.request().postDataJSON();
    check(widerRes.status() === 200 && widerSent.options.robot_radius === 0.45 && widerSent.options.safety_margin === 0.1,
      'the footprint and margin typed in are planned with', `${widerRes.status()} ${JSON.stringify(widerSent.options)}`);
    await page.fill('#opt-robot-radius', '0.3');
    await page.fill('#opt-safety-margin', '0');
    await page.check('#auto-plan');

    check(problems.length === 0, 'no console errors while loading and planning', problems.join(' ; '));
    const before = problems.length;

    // ---- an API error is displayed: expansions above the server's cap ----
    await page.fill('#opt-expansions', '100000000');
    const failed = page.waitForResponse((r) => r.url().endsWith('/v1/plan') && r.request().method() === 'POST');
    await page.click('#plan');
    const bad = await failed;
    const problem = await bad.json();
    check(bad.status() >= 400 && bad.status() < 500, 'a bad request is answered with a 4xx', String(bad.status()));
    await page.waitForSelector('#error:not([hidden])', { timeout: 3000 }).catch(() => null);
    const shown = await page.locator('#error').innerText().catch(() => '');
    check(shown.includes(String(bad.status())) && shown.includes(problem.detail), 'the error box shows status and detail', shown.replace(/\n/g, ' | '));
    const pointers = (problem.errors || []).map((e) => e.pointer).filter(Boolean);
    check(pointers.every((p) => shown.includes(p)), 'the error box shows every pointer', pointers.join(','));
    await page.screenshot({ path: path.join(args.out, 'viewer_error.png') });

    // ---- a malformed recorded request, through the JSON box ----
    await page.fill('#request-json', '{"robot": {"x": 0, "y": 0, "theta": 0}, "human": ');
    const malformed = page.waitForResponse((r) => r.url().endsWith('/v1/plan'));
    await page.click('#send-json');
    const mal = await malformed;
    const malBody = await mal.json();
    await page.waitForFunction((d) => document.getElementById('error-detail').textContent === d, malBody.detail, { timeout: 3000 }).catch(() => null);
    check(mal.status() === 400 && (await page.locator('#error-detail').innerText()) === malBody.detail, 'malformed JSON is explained', malBody.detail);

    // ---- a recorded request loads and plans again ----
    const recorded = { ...sent, options: { ...sent.options, expansions: 150, robot_radius: 0.35 } };
    await page.fill('#request-json', JSON.stringify(recorded));
    const again = page.waitForResponse((r) => r.url().endsWith('/v1/plan'));
    await page.click('#send-json');
    const ok2 = await again;
    check(ok2.status() === 200, 'a recorded request plans', String(ok2.status()));
    await page.waitForFunction(() => document.getElementById('error').hidden);
    check(await page.locator('#opt-expansions').inputValue() === '150' &&
          await page.locator('#opt-robot-radius').inputValue() === '0.35', 'the recorded options are adopted');

    // Chromium logs every 4xx fetch as "Failed to load resource"; only the statuses provoked above may appear.
    const provoked = [bad.status(), mal.status()];
    const unexpected = problems.slice(before).filter((p) => {
      const m = /Failed to load resource: the server responded with a status of (\d+)/.exec(p);
      return !m || !provoked.includes(Number(m[1]));
    });
    check(unexpected.length === 0, 'no console errors but the provoked 4xx answers', unexpected.join(' ; '));
  } finally {
    await context.close();
    fs.rmSync(profile, { recursive: true, force: true });
    proc.kill('SIGTERM');
    await new Promise((r) => { if (proc.exitCode !== null) r(); else proc.on('exit', r); });
  }
}

main().then(() => {
  console.log(failures ? `${failures} check(s) failed` : 'all checks passed');
  process.exit(failures ? 1 : 0);
}, (e) => { console.error(e); process.exit(1); });
