// The operator's page: live view from /api/events (Server-Sent Events),
// commands to /api/command with the operator's token (kept in this tab only).
'use strict';
const $ = (id) => document.getElementById(id);
let token = sessionStorage.getItem('ovicut-token') || '';
let view = null;
let alarmSig = '';

function fmtTime(ms) {
  const d = new Date(ms);
  return d.toLocaleTimeString('en-GB', { hour12: false });
}

function setLogin() {
  $('login-form').hidden = !!token;
  $('logged-in').hidden = !token;
  render();
}

function say(text, refused) {
  $('message').textContent = text;
  $('message').className = refused ? 'refused' : '';
}

async function command(cmd, alarm) {
  const body = alarm ? { command: cmd, alarm: alarm } : { command: cmd };
  const headers = { 'Content-Type': 'application/json' };
  if (token) headers['Authorization'] = 'Bearer ' + token;
  try {
    const r = await fetch('/api/command', { method: 'POST', headers, body: JSON.stringify(body) });
    const j = await r.json();
    if (r.status === 401 && token) { token = ''; sessionStorage.removeItem('ovicut-token'); setLogin(); }
    if (r.ok) say(cmd + ': ' + (j.text || j.verdict), false);
    else say(cmd + ' refused: ' + (j.text || j.error || r.status), true);
  } catch (e) {
    say(cmd + ': no answer from the controller', true);
  }
}

function render() {
  const allowed = view ? view.allowed : [];
  document.querySelectorAll('button[data-cmd]').forEach((b) => {
    b.disabled = !view || view.read_only || !token || !allowed.includes(b.dataset.cmd);
  });
  if (!view) return;
  const s = view.status;
  $('state').textContent = s.state;
  $('mode').textContent = s.mode;
  $('carcass').textContent = s.carcass_id ? s.carcass_id : 'none';
  $('phase').textContent = s.phase || '—';
  $('completed').textContent = s.counters.carcasses_completed;
  $('aborted').textContent = s.counters.carcasses_aborted;
  $('cuts').textContent = s.counters.cuts_done;
  $('rate').textContent = view.carcasses_per_hour > 0 ? view.carcasses_per_hour.toFixed(1) : '—';
  $('cycle').textContent = s.last_cycle_time_s > 0 ? s.last_cycle_time_s.toFixed(1) + ' s' : '—';
  for (const k of Object.keys(view.health)) $('h-' + k).className = view.health[k] ? 'ok' : '';
  // Rebuilt only when the board changes: a button replaced under a gloved
  // finger would lose the press.
  const sig = JSON.stringify([view.alarms, view.read_only, !!token]);
  if (sig === alarmSig) return;
  alarmSig = sig;
  const ul = $('alarms');
  ul.replaceChildren();
  if (view.alarms.length === 0) {
    const li = document.createElement('li');
    li.className = 'none';
    li.textContent = 'none';
    ul.append(li);
  }
  for (const a of view.alarms) {
    const li = document.createElement('li');
    li.className = a.acknowledged ? 'acked' : '';
    li.dataset.code = a.code;
    const head = document.createElement('div');
    const code = document.createElement('span');
    code.className = 'code';
    code.textContent = a.code;
    const time = document.createElement('span');
    time.className = 'time';
    time.textContent = fmtTime(a.since_ms);
    head.append(code, time);
    const text = document.createElement('div');
    text.className = 'text';
    text.textContent = a.text;
    li.append(head, text);
    if (a.acknowledged) {
      const by = document.createElement('div');
      by.className = 'text';
      by.textContent = 'acknowledged (' + a.acknowledged_by + ')';
      li.append(by);
    } else {
      const b = document.createElement('button');
      b.className = 'small ack';
      b.textContent = 'Acknowledge';
      b.disabled = view.read_only || !token;
      b.addEventListener('click', () => command('Acknowledge', a.code));
      li.append(b);
    }
    ul.append(li);
  }
}

let lastPlanCarcass = -1;
function refreshSide() {
  fetch('/api/calibration').then((r) => r.json()).then((c) => {
    const el = $('calibration');
    const age = c.age_days !== undefined ? ', ' + c.age_days.toFixed(1) + ' days old' : '';
    el.textContent = (c.valid ? 'valid' : 'INVALID') + age + (c.error ? ': ' + c.error : '');
    el.className = c.valid ? 'valid' : 'invalid';
  }).catch(() => {});
  const done = view ? view.status.counters.carcasses_completed + view.status.counters.carcasses_aborted : 0;
  if (done !== lastPlanCarcass || (view && view.status.phase === 'cut')) {
    lastPlanCarcass = done;
    $('plan').src = '/api/plan/latest.svg?t=' + Date.now();
  }
}

function connect() {
  const es = new EventSource('/api/events');
  es.onopen = () => { $('link').textContent = 'live'; };
  es.onmessage = (e) => { view = JSON.parse(e.data); render(); };
  es.onerror = () => { $('link').textContent = 'connection lost; retrying…'; };
}

$('login-form').addEventListener('submit', (e) => {
  e.preventDefault();
  token = $('token').value.trim();
  $('token').value = '';
  if (token) sessionStorage.setItem('ovicut-token', token);
  setLogin();
});
$('logout').addEventListener('click', () => { token = ''; sessionStorage.removeItem('ovicut-token'); setLogin(); });
document.querySelectorAll('button[data-cmd]').forEach((b) => b.addEventListener('click', () => command(b.dataset.cmd)));
$('plan').addEventListener('load', () => { $('plan').hidden = false; });
$('plan').addEventListener('error', () => { $('plan').hidden = true; });
setLogin();
connect();
refreshSide();
setInterval(refreshSide, 5000);
