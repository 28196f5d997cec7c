// Side panels: the file summary (the fields of `c3dtool info`), the
// parameter tree and the library's diagnostics.

function el(tag, text, cls) {
  const e = document.createElement(tag);
  if (text !== undefined) e.textContent = text;
  if (cls) e.className = cls;
  return e;
}

// The shortest text that reads back to the same float32 (c3dtool's rule
// for numbers); integers and doubles that are no float as they are.
export function numberText(v) {
  if (typeof v !== 'number' || !Number.isFinite(v) || Number.isInteger(v)) return String(v);
  const f = Math.fround(v);
  if (f !== v) return String(v);
  for (let d = 1; d <= 9; d++) {
    const t = Number(f.toPrecision(d));
    if (Math.fround(t) === f) return String(t);
  }
  return String(v);
}

export function fillSummary(table, trial, name) {
  const i = trial.info;
  const rows = [
    ['file', name], ['size', `${i.fileSize} bytes`],
    ['processor', i.processor], ['storage', i.storage], ['analog format', i.analogFormat],
    ['frames', `${i.frames}` + (i.framesDeclared !== i.frames ? ` (declared ${i.framesDeclared})` : '')],
    ['first / last frame', `${i.firstFrame} / ${i.lastFrame}`],
    ['point rate', `${i.pointRate} Hz`], ['analog rate', `${i.analogRate} Hz`],
    ['points', i.points], ['analog channels', i.analogChannels],
    ['samples per frame', i.samplesPerFrame], ['events', i.events], ['force plates', i.forcePlates],
    ['point scale', i.pointScale], ['gen scale', i.genScale], ['point units', trial.points.unit],
  ];
  table.replaceChildren(...rows.map(([k, v]) => {
    const tr = el('tr');
    tr.append(el('td', k), el('td', numberText(v)));
    return tr;
  }));
}

function valueText(p) {
  if (p.type === 'char') return p.values.map((s) => JSON.stringify(s)).join(', ');
  const shown = p.values.slice(0, 400).map(numberText);
  return shown.join(', ') + (p.values.length > 400 ? `, … (${p.values.length} values)` : '');
}

// The lines of one group's parameters, added the first time they are needed
// (a file may hold thousands of values).
function fillGroup(d, g) {
  if (d.dataset.filled) return;
  d.dataset.filled = '1';
  for (const p of g.parameters) {
    const line = el('div', undefined, 'p');
    line.dataset.key = `${g.name}:${p.name} ${p.description}`.toUpperCase();
    const name = el('b', `${p.name}`);
    name.title = p.description;
    const dims = p.dims.length ? `[${p.dims.join('×')}]` : '';
    line.append(name, ` ${p.type}${dims} = `, valueText(p));
    d.append(line);
  }
}

export function fillParameters(box, trial) {
  const groups = trial.groups.map((g) => {
    const d = el('details');
    const s = el('summary', `${g.name} (${g.parameters.length})`);
    if (g.description) s.title = g.description;
    d.append(s);
    d.addEventListener('toggle', () => { if (d.open) fillGroup(d, g); });
    return d;
  });
  // a filter over GROUP:NAME and descriptions: the groups holding a match
  // open with only the matching lines
  const filter = el('input');
  filter.type = 'search';
  filter.placeholder = 'filter: RATE, FORCE_PLATFORM:, …';
  filter.style.width = '100%';
  filter.oninput = () => {
    const q = filter.value.trim().toUpperCase();
    trial.groups.forEach((g, k) => {
      const d = groups[k];
      const hit = !q || g.parameters.some((p) => `${g.name}:${p.name} ${p.description}`.toUpperCase().includes(q));
      d.hidden = !hit;
      if (!q) return d.querySelectorAll('.p').forEach((line) => { line.hidden = false; });
      if (!hit) return undefined;
      fillGroup(d, g);
      d.open = true;
      d.querySelectorAll('.p').forEach((line) => { line.hidden = !line.dataset.key.includes(q); });
      return undefined;
    });
  };
  const orphans = trial.parameters.filter((p) => !trial.groups.some((g) => g.id === p.groupId));
  if (orphans.length) {
    const d = el('details');
    d.append(el('summary', `(no group) (${orphans.length})`));
    for (const p of orphans) d.append(el('div', `${p.name} = ${valueText(p)}`, 'p'));
    groups.push(d);
  }
  box.replaceChildren(filter, ...groups);
}

export function fillDiagnostics(list, count, trial) {
  count.textContent = `(${trial.diagnostics.length})`;
  if (!trial.diagnostics.length) {
    list.replaceChildren(el('li', 'none: the file reads as the specification says'));
    return;
  }
  list.replaceChildren(...trial.diagnostics.map((d) => {
    const li = el('li');
    li.append(el('b', d.name), ` at byte ${d.offset}: ${d.message}`);
    return li;
  }));
}
