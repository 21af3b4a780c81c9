// A drop-or-choose upload card for one document (a vehicle JSON, a drive cycle CSV/JSON/
// text): name field, drop zone, server errors listed with their JSON pointers.
import {request, ApiError} from './api.js';
import {h, field, setFieldError, message, uid} from './dom.js';

const TYPES = {json: 'application/json', csv: 'text/csv', txt: 'text/plain'};

// One file from `dropZone` (dropped) or `fileInput` (chosen) goes to take(file).
export function wireDropZone(dropZone, fileInput, take) {
  dropZone.addEventListener('dragover', (e) => { e.preventDefault(); dropZone.classList.add('over'); });
  dropZone.addEventListener('dragleave', () => dropZone.classList.remove('over'));
  dropZone.addEventListener('drop', (e) => {
    e.preventDefault();
    dropZone.classList.remove('over');
    if (e.dataTransfer.files.length) take(e.dataTransfer.files[0]);
  });
  fileInput.addEventListener('change', () => { if (fileInput.files.length) take(fileInput.files[0]); });
}

// The resource name typed in `nameInput`, or null after marking it (a name is a URL path
// segment: letters, digits, dot, underscore, dash).
export function nameOrMark(nameInput) {
  const name = nameInput.value.trim();
  if (/^[A-Za-z0-9._-]+$/.test(name)) return name;
  setFieldError(nameInput, 'A name of letters, digits, dot, underscore or dash is needed.');
  nameInput.focus();
  return null;
}

// {title, what ('vehicle'), accept ('.json'), url(name) -> POST target, onStored(info)}
export function docUploader({title, what, accept, url, onStored, testid}) {
  let file = null;
  let text = '';
  const nameInput = h('input', {type: 'text', name: 'name', required: true, autocomplete: 'off',
    pattern: '[A-Za-z0-9._-]+'});
  const fileInput = h('input', {type: 'file', accept, class: 'visually-hidden', id: uid('file'), 'aria-label': `Choose a ${what} file`,
    'data-testid': testid ? `${testid}-file` : null});
  const chosen = h('p', {class: 'chosen', 'aria-live': 'polite'}, 'No file chosen.');
  const dropZone = h('div', {class: 'drop-zone small file-row'},
    h('p', {}, `Drop a ${what} file (${accept}) here, or `),
    h('label', {for: fileInput.id, class: 'button'}, 'choose a file…'), fileInput, chosen,
    h('span', {class: 'field-error', role: 'alert', hidden: true}));
  const status = h('div', {class: 'form-status'});
  const submit = h('button', {type: 'submit', class: 'primary', disabled: true}, `Upload ${what}`);
  const form = h('form', {class: 'card upload', novalidate: true, 'data-testid': testid},
    h('h2', {}, title), field('Name', nameInput, 'letters, digits, . _ -').row, dropZone, status,
    h('div', {class: 'actions'}, submit));

  async function take(f) {
    submit.disabled = true;  // until the new file is read
    file = null;
    text = await f.text();
    file = f;
    status.replaceChildren();
    setFieldError(dropZone, '');
    chosen.textContent = `${f.name} (${Math.round(f.size / 102.4) / 10} kB)`;
    if (!nameInput.value) {
      let name = f.name.replace(/\.[^.]+$/, '');
      if (/\.json$/i.test(f.name)) {
        try { name = JSON.parse(text).name || name; } catch { /* the server will say */ }
      }
      nameInput.value = name.replace(/[^A-Za-z0-9._-]/g, '-');
    }
    submit.disabled = false;
  }
  wireDropZone(dropZone, fileInput, take);

  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    status.replaceChildren();
    setFieldError(nameInput, '');
    setFieldError(dropZone, '');
    const name = nameOrMark(nameInput);
    if (!name) return;
    const ext = (file.name.match(/\.([^.]+)$/) || [])[1] || 'txt';
    submit.disabled = true;
    try {
      const response = await request('POST', url(name), {body: text,
        headers: {'Content-Type': TYPES[ext.toLowerCase()] || 'text/plain'}});
      const info = await response.json();
      status.append(message('ok', `${response.status === 201 ? 'Stored' : 'Unchanged: already stored as'} ${what} ${info.name} version ${info.version}.`));
      if (onStored) onStored(info);
    } catch (err) {
      const errors = err instanceof ApiError ? err.fieldErrors : [];
      if (errors.length) setFieldError(dropZone, errors.map((e) => `${e.pointer}: ${e.detail}`).join('; '));
      status.append(message('error', err.message));
    } finally {
      submit.disabled = !file;
    }
  });
  return form;
}
