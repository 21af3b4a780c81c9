// The calibration upload card of the calibrations list (issue 17): a calibration (or shift
// schedule) JSON dropped or chosen, its name and an optional note; POST
// /api/v1/calibrations/{name}?note= stores it as the next draft version. The server's field
// errors (every one at once) appear at the field they name: /name at the name, a pointer
// into a section of the document (/schedule/..., /shift_logic/..., /torque_split/...) at
// that section's row, anything else at the drop zone. onStored(info) after a 201/200.
import {request, ApiError} from './api.js';
import {h, field, setFieldError, clearFieldErrors, message, uid} from './dom.js';
import {wireDropZone, nameOrMark} from './docupload.js';

// A short description of one top-level member of the document.
function describe(key, value) {
  if (key === 'schedule' && value && typeof value === 'object') {
    const layers = Array.isArray(value.soc_pct) ? value.soc_pct.length : Array.isArray(value.gear_map) ? value.gear_map.length : 0;
    return `shift schedule${layers > 1 ? `, ${layers} SOC layers (3-D)` : layers === 1 ? ', one layer (2-D)' : ''}`;
  }
  if (value && typeof value === 'object' && !Array.isArray(value)) return `${Object.keys(value).length} fields`;
  return JSON.stringify(value).slice(0, 60);
}

// The row an error pointer belongs to: the section row whose pointer is its longest prefix.
function rowFor(pointer, rows) {
  let best = null;
  for (const row of rows) {
    const p = row.dataset.field;
    if ((pointer === p || pointer.startsWith(`${p}/`)) && (!best || p.length > best.dataset.field.length)) best = row;
  }
  return best;
}

export function calibrationUploader({onStored}) {
  let file = null;
  let text = '';
  const nameInput = h('input', {type: 'text', name: 'name', required: true, autocomplete: 'off', pattern: '[A-Za-z0-9._-]+'});
  const noteInput = h('input', {type: 'text', name: 'note', autocomplete: 'off'});
  const fileInput = h('input', {type: 'file', accept: '.json,application/json', class: 'visually-hidden', id: uid('file'),
    'aria-label': 'Choose a calibration JSON file', 'data-testid': 'calibration-upload-file'});
  const chosen = h('p', {class: 'chosen', 'aria-live': 'polite'}, 'No file chosen.');
  const dropZone = h('div', {class: 'drop-zone small file-row', 'data-testid': 'calibration-drop', 'data-field': '/'},
    h('p', {}, 'Drop a calibration or shift-schedule JSON (an export in format json) here, or '),
    h('label', {for: fileInput.id, class: 'button'}, 'choose a file…'), fileInput, chosen,
    h('span', {class: 'field-error', role: 'alert', hidden: true}));
  const sections = h('div', {class: 'sections', 'data-testid': 'calibration-sections'});
  const status = h('div', {class: 'form-status'});
  const submit = h('button', {type: 'submit', class: 'primary', disabled: true}, 'Upload calibration');
  const form = h('form', {class: 'card upload', novalidate: true, 'data-testid': 'calibration-upload'},
    h('h2', {}, 'Upload a calibration'),
    field('Name', nameInput, 'letters, digits, . _ - (the next version of this name, a draft)').row,
    field('Note', noteInput, 'optional, stored with the version').row, dropZone, sections, status,
    h('div', {class: 'actions'}, submit));

  // One row per top-level member of the document, so an error can be shown at it.
  function showSections(doc) {
    const rows = doc && typeof doc === 'object' && !Array.isArray(doc)
      ? Object.entries(doc).filter(([key]) => key !== 'name').map(([key, value]) => h('div', {class: 'file-row', 'data-field': `/${key}`},
        h('code', {}, key), ' ', h('span', {class: 'hint'}, describe(key, value)),
        h('span', {class: 'field-error', role: 'alert', hidden: true})))
      : [];
    sections.replaceChildren(...rows);
  }

  async function take(f) {
    submit.disabled = true;  // until the new file is read
    file = null;
    text = await f.text();
    file = f;
    status.replaceChildren();
    clearFieldErrors(form);
    chosen.textContent = `${f.name} (${Math.round(f.size / 102.4) / 10} kB)`;
    let doc = null;
    try { doc = JSON.parse(text); } catch { /* the server will say where */ }
    showSections(doc);
    if (!nameInput.value) {
      const name = (doc && typeof doc.name === 'string' && doc.name) || f.name.replace(/\.[^.]+$/, '');
      nameInput.value = name.replace(/[^A-Za-z0-9._-]/g, '-');
    }
    submit.disabled = false;
  }
  wireDropZone(dropZone, fileInput, take);

  // Every error at its field: several at one field are listed together.
  function showErrors(errors) {
    const rows = [...sections.querySelectorAll('.file-row')];
    const byTarget = new Map();
    for (const e of errors) {
      const target = e.pointer === '/name' ? nameInput : rowFor(e.pointer, rows) || dropZone;
      if (!byTarget.has(target)) byTarget.set(target, []);
      byTarget.get(target).push(target === nameInput ? e.detail : `${e.pointer}: ${e.detail}`);
    }
    for (const [target, texts] of byTarget) setFieldError(target, texts.join('; '));
  }

  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    status.replaceChildren();
    clearFieldErrors(form);
    const name = nameOrMark(nameInput);
    if (!name) return;
    submit.disabled = true;
    const note = noteInput.value.trim();
    try {
      const response = await request('POST', `/api/v1/calibrations/${encodeURIComponent(name)}${note ? `?note=${encodeURIComponent(note)}` : ''}`,
        {body: text, headers: {'Content-Type': 'application/json'}});
      const info = await response.json();
      status.append(message('ok', `${response.status === 201 ? 'Stored' : 'Unchanged: already stored as'} calibration ${info.name} version ${info.version}.`));
      if (onStored) onStored(info);
    } catch (err) {
      const errors = err instanceof ApiError ? err.fieldErrors : [];
      if (errors.length) showErrors(errors);
      status.append(message('error', errors.length > 1 ? `${errors.length} fields are invalid; each is marked.` : err.message));
    } finally {
      submit.disabled = !file;
    }
  });
  return form;
}
