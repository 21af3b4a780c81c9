// The list of a versioned resource (vehicles, cycles, maps of one kind): name, latest
// version, number of versions, last update; refresh() reloads it.
import {getJson, enc} from './api.js';
import {h, mount, table, fmtDate, errorBox} from './dom.js';

// url: the list endpoint; key: the array's key in its answer; base: the page hash prefix
// of one item ('#/cycles'); noun: for the empty text. extra: {headers: [..], cells(item) ->
// Promise<[text..]>, text: false} adds columns filled in as each item's cells resolve (numbers,
// right-aligned, unless `text`).
export function versionedList({url, key, base, noun, extra = null}) {
  const el = h('div', {});
  const refresh = async () => {
    try {
      const items = (await getJson(url))[key];
      const rows = items.map((item) => {
        const more = extra ? extra.headers.map(() => h('td', {class: extra.text ? 'text' : 'num'}, '…')) : [];
        if (extra) {
          extra.cells(item).then((values) => values.forEach((v, i) => { more[i].textContent = v; }),
            () => more.forEach((td) => { td.textContent = '—'; }));
        }
        return h('tr', {'data-name': item.name},
          h('td', {}, h('a', {href: `${base}/${enc(item.name)}`}, item.name)), h('td', {class: 'num'}, item.latest_version),
          h('td', {class: 'num'}, item.versions), more, h('td', {}, fmtDate(item.updated_at)));
      });
      mount(el, items.length
        ? table(['Name', 'Latest version', 'Versions', ...(extra ? extra.headers : []), 'Updated'], rows, {class: 'list'})
        : h('p', {class: 'empty'}, `No ${noun} yet.`));
    } catch (err) {
      mount(el, errorBox(err));
    }
  };
  return {el, refresh};
}
