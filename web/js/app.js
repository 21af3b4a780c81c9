// The page shell: sign-in state, the hash router and the navigation. Each view module
// exports render(container, params, query) and may return a cleanup function (stops its
// timers and plots) that runs before the next view is shown.
import {session, signIn, signOut, setUnauthorizedHandler} from './api.js';
import {h, mount, errorBox} from './dom.js';
import * as signin from './views/signin.js';
import * as maps from './views/maps.js';
import * as vehicles from './views/vehicles.js';
import * as cycles from './views/cycles.js';
import * as generate from './views/generate.js';
import * as calibrations from './views/calibrations.js';
import * as simulate from './views/simulate.js';
import * as runs from './views/runs.js';
import * as testruns from './views/testruns.js';
import * as jobs from './views/jobs.js';
import * as studies from './views/studies.js';

// [pattern, view, names of the captured segments]
const ROUTES = [
  [/^\/signin$/, signin, []],
  [/^\/maps$/, maps, []],
  [/^\/maps\/(engine|motor|battery)\/([^/]+)(?:\/(\d+))?$/, maps, ['kind', 'name', 'version']],
  [/^\/vehicles$/, vehicles, []],
  [/^\/vehicles\/([^/]+)(?:\/(\d+))?$/, vehicles, ['name', 'version']],
  [/^\/cycles$/, cycles, []],
  [/^\/cycles\/([^/]+)$/, cycles, ['name']],
  [/^\/generate$/, generate, []],
  [/^\/calibrations$/, calibrations, []],
  [/^\/(released)$/, calibrations, ['released']],
  [/^\/calibrations\/([^/]+)(?:\/(\d+))?$/, calibrations, ['name', 'version']],
  [/^\/simulate$/, simulate, []],
  [/^\/runs$/, runs, []],
  [/^\/runs\/(\d+)$/, runs, ['id']],
  [/^\/compare\/([\d,]+)$/, runs, ['compare']],
  [/^\/testruns$/, testruns, []],
  [/^\/testruns\/([^/]+)(?:\/(\d+))?$/, testruns, ['name', 'version']],
  [/^\/jobs$/, jobs, []],
  [/^\/studies$/, studies, []],
];

const view = document.getElementById('view');
let cleanup = null;
let renderSeq = 0;

const homeOf = (user) => (user && user.role === 'vehicle' ? '#/released' : '#/maps');

// Where to go after signing in: the page the tab was asked for, if the role may see it
// (a vehicle token reads released calibrations only), else the role's home page.
function afterSignIn() {
  const home = homeOf(session.user);
  const next = sessionStorage.getItem('hevcal.after-signin') || '';
  sessionStorage.removeItem('hevcal.after-signin');
  if (!next || next === '#/signin') return home;
  if (session.user.role === 'vehicle' && !/^#\/(released|calibrations\/[^/?]+)/.test(next)) return home;
  return next;
}

function parseHash() {
  const start = homeOf(session.user).slice(1);
  const hash = decodeURIComponent(location.hash.replace(/^#/, '')) || start;
  const [path, queryText = ''] = hash.split('?');
  return {path, query: new URLSearchParams(queryText)};
}

function showUser() {
  const signedIn = Boolean(session.user);
  document.getElementById('nav').hidden = !signedIn;
  document.getElementById('user').hidden = !signedIn;
  if (signedIn) {
    document.getElementById('user-name').textContent = session.user.name;
    document.getElementById('user-role').textContent = session.user.role;
    document.getElementById('user-role').title = `${session.user.name} (${session.user.role})`;
  }
  document.querySelector('header .brand').setAttribute('href', homeOf(session.user));
  // Vehicle tokens read released calibrations only: one menu entry.
  const vehicle = signedIn && session.user.role === 'vehicle';
  for (const li of document.querySelectorAll('#nav li')) {
    li.hidden = vehicle !== (li.dataset.role === 'vehicle');
  }
  for (const a of document.querySelectorAll('#nav a')) {
    const current = location.hash.startsWith(a.getAttribute('href'));
    if (current) a.setAttribute('aria-current', 'page');
    else a.removeAttribute('aria-current');
  }
}

async function route() {
  const seq = ++renderSeq;
  if (cleanup) {
    try { cleanup(); } catch (err) { console.warn('view cleanup failed', err); }
    cleanup = null;
  }
  let {path, query} = parseHash();
  if (!session.user && path !== '/signin') {
    // A tab opened at the bare address has no page to come back to: the role's home then.
    if (location.hash) sessionStorage.setItem('hevcal.after-signin', location.hash);
    else sessionStorage.removeItem('hevcal.after-signin');
    location.replace('#/signin');
    return;
  }
  if (session.user && path === '/signin') {
    location.replace(afterSignIn());
    return;
  }
  showUser();
  const match = ROUTES.map(([re, module, names]) => {
    const m = path.match(re);
    return m ? {module, params: Object.fromEntries(names.map((n, i) => [n, m[i + 1]]))} : null;
  }).find(Boolean);
  if (!match) {
    mount(view, h('h1', {}, 'Not found'), h('p', {}, 'No page at ', h('code', {}, path), '. ',
      h('a', {href: homeOf(session.user)}, 'Go to the start page.')));
    return;
  }
  view.replaceChildren();
  view.setAttribute('aria-busy', 'true');
  try {
    const result = await match.module.render(view, match.params, query);
    if (seq === renderSeq) cleanup = typeof result === 'function' ? result : null;
    else if (typeof result === 'function') result();
  } catch (err) {
    if (seq === renderSeq) view.appendChild(errorBox(err));
  } finally {
    if (seq === renderSeq) view.removeAttribute('aria-busy');
  }
  if (seq === renderSeq) {
    const heading = view.querySelector('h1');
    document.title = heading ? `${heading.textContent} — hevcal` : 'hevcal';
    // After a navigation from the menu or a link, keyboard and screen-reader users land on
    // the new page's heading (a view that focuses a control itself keeps that).
    const active = document.activeElement;
    if (heading && (!active || active === document.body || active.closest('nav, .crumbs, #view a'))) {
      heading.setAttribute('tabindex', '-1');
      heading.focus({preventScroll: true});
    }
  }
}

// The sign-in view fires 'hevcal:signed-in' once the token is accepted.
window.addEventListener('hevcal:signed-in', () => {
  showUser();
  location.hash = afterSignIn();
});

setUnauthorizedHandler(() => {
  signOut();
  if (!location.hash.startsWith('#/signin')) location.hash = '#/signin';
});

document.getElementById('sign-out').addEventListener('click', () => {
  signOut();
  location.hash = '#/signin';
});

window.addEventListener('hashchange', route);

async function start() {
  if (session.token) {
    try { await signIn(session.token); } catch { signOut(); }
  }
  await route();
}
start();
