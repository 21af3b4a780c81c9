// The REST client: every /api/v1 call carries the bearer token kept in sessionStorage (the
// browser session only). Errors are RFC 9457 problem+json; they come back as ApiError with
// the problem object (and its errors[{pointer, detail}]) attached.

const TOKEN_KEY = 'hevcal.token';

export class ApiError extends Error {
  constructor(status, problem, fallback) {
    super((problem && (problem.detail || problem.title)) || fallback || `HTTP ${status}`);
    this.status = status;
    this.problem = problem || null;
  }
  // [{pointer, detail}] of a validation problem ([] when none).
  get fieldErrors() {
    const errors = this.problem && Array.isArray(this.problem.errors) ? this.problem.errors : [];
    return errors.filter((e) => e && typeof e.pointer === 'string');
  }
}

export const session = {
  get token() { return sessionStorage.getItem(TOKEN_KEY) || ''; },
  set token(value) {
    if (value) sessionStorage.setItem(TOKEN_KEY, value);
    else sessionStorage.removeItem(TOKEN_KEY);
  },
  user: null,  // {name, role, access} once signed in (GET /api/v1/whoami)
};

// True when the signed-in role may do `what`: 'read' | 'write' | 'release' | 'admin'. The
// server says which access levels the role has (whoami's `access`); the page ranks nothing.
export function can(what) {
  const access = session.user && Array.isArray(session.user.access) ? session.user.access : [];
  return access.includes(what);
}

let onUnauthorized = () => {};
export function setUnauthorizedHandler(fn) { onUnauthorized = fn; }

async function problemOf(response) {
  const type = response.headers.get('content-type') || '';
  if (type.includes('json')) {
    try { return await response.json(); } catch { return null; }
  }
  const text = await response.text().catch(() => '');
  return text ? {detail: text.slice(0, 300)} : null;
}

// fetch() with the token; resolves to the Response (2xx/304) or throws ApiError.
export async function request(method, path, {body, headers = {}, signal} = {}) {
  const init = {method, headers: {...headers}, signal};
  if (session.token) init.headers.Authorization = `Bearer ${session.token}`;
  if (body instanceof FormData || body instanceof Blob || typeof body === 'string') {
    init.body = body;
  } else if (body !== undefined) {
    init.body = JSON.stringify(body);
    init.headers['Content-Type'] = 'application/json';
  }
  const response = await fetch(path, init);
  if (response.ok || response.status === 304) return response;
  const problem = await problemOf(response);
  const error = new ApiError(response.status, problem, response.statusText);
  if (response.status === 401) onUnauthorized(error);
  throw error;
}

export async function getJson(path, options) {
  const response = await request('GET', path, options);
  return response.json();
}

export async function postJson(path, body, options = {}) {
  const response = await request('POST', path, {...options, body});
  const text = await response.text();
  return text ? JSON.parse(text) : {};
}

export async function del(path) {
  const response = await request('DELETE', path);
  const text = await response.text();
  return text ? JSON.parse(text) : {};
}

// Signs in with `token`: asks the server who it belongs to; throws ApiError when refused.
export async function signIn(token) {
  const response = await fetch('/api/v1/whoami', {headers: {Authorization: `Bearer ${token}`}});
  if (!response.ok) throw new ApiError(response.status, await problemOf(response), 'sign-in refused');
  session.user = await response.json();
  session.token = token;
  return session.user;
}

export function signOut() {
  session.token = '';
  session.user = null;
}

export const enc = encodeURIComponent;
