// Time-series charts linked to the time cursor (uPlot): a marker's X/Y/Z,
// a model output, an analog channel in physical units, a plate's
// force/moment/CoP.  Several charts at once; drag to zoom, double-click
// to reset; a click moves the cursor to that time.
import uPlot from 'uplot';

const COLOURS = ['#ff6b6b', '#51cf66', '#4dabf7'];

// Every series a chart can show: { id, group, name, unit, rate, columns() }.
export function chartSources(trial) {
  const out = [];
  const { points, analog, info } = trial;
  const frames = info.frames, n = info.points;
  const pointColumn = (i, a) => () => {
    const col = new Float64Array(frames);
    for (let f = 0; f < frames; f++) col[f] = points.data[(f * n + i) * 3 + a];
    return col;
  };
  points.labels.forEach((label, i) => {
    const kind = points.kinds[i];
    out.push({
      id: `p${i}`, group: kind === 'marker' ? 'Markers' : `Model outputs (${kind})`,
      name: label, unit: points.units[i], rate: 'point',
      names: ['X', 'Y', 'Z'], columns: () => [0, 1, 2].map((a) => pointColumn(i, a)()),
    });
  });
  const channels = info.analogChannels;
  analog.labels.forEach((label, c) => {
    out.push({
      id: `a${c}`, group: 'Analog', name: label, unit: analog.units[c], rate: 'analog',
      names: [label],
      columns: () => {
        const col = new Float64Array(analog.samples);
        for (let s = 0; s < analog.samples; s++) col[s] = analog.physical[s * channels + c];
        return [col];
      },
    });
  });
  trial.plates.forEach((p) => {
    if (!p.forces) return;
    const comp = (arr, a) => {
      const col = new Float64Array(p.forces.samples);
      for (let s = 0; s < col.length; s++) col[s] = arr[s * 3 + a];
      return col;
    };
    const unit = points.unit;
    for (const [key, label, u] of [['force', 'force', 'N'], ['moment', 'moment', `N·${unit}`], ['cop', 'CoP', unit]]) {
      out.push({
        id: `f${p.plate}${key}`, group: 'Force plates', name: `plate ${p.plate} ${label}`, unit: u, rate: p.forces.rate,
        names: ['X', 'Y', 'Z'], columns: () => [0, 1, 2].map((a) => comp(p.forces[key], a)),
      });
    }
  });
  return out;
}

export class Charts {
  constructor(container, onSeek, origin) {
    this.container = container;
    this.onSeek = onSeek;
    this.origin = origin; // the time of frame index 0 in the page's time base
    this.charts = [];
  }

  load(trial) {
    for (const c of this.charts) c.plot?.destroy();
    this.container.innerHTML = '';
    this.charts = [];
    this.trial = trial;
    this.sources = chartSources(trial);
    this.time = 0;
  }

  // Adds a chart showing source id (or the first useful one).
  add(id) {
    if (!this.sources?.length) return null;
    const wrap = document.createElement('div');
    wrap.className = 'chart';
    const select = document.createElement('select');
    const groups = new Map();
    for (const s of this.sources) {
      if (!groups.has(s.group)) {
        const g = document.createElement('optgroup');
        g.label = s.group;
        groups.set(s.group, g);
        select.appendChild(g);
      }
      const o = document.createElement('option');
      o.value = s.id;
      o.textContent = s.unit ? `${s.name} (${s.unit})` : s.name;
      groups.get(s.group).appendChild(o);
    }
    const remove = document.createElement('button');
    remove.textContent = '×';
    remove.title = 'remove this chart';
    const plotBox = document.createElement('div');
    wrap.append(select, remove, plotBox);
    this.container.appendChild(wrap);
    const chart = { wrap, select, plotBox, plot: null };
    this.charts.push(chart);
    select.value = id || this.sources[0].id;
    select.onchange = () => this.show(chart, select.value);
    remove.onclick = () => {
      chart.plot?.destroy();
      wrap.remove();
      this.charts = this.charts.filter((c) => c !== chart);
    };
    this.show(chart, select.value);
    return chart;
  }

  show(chart, id) {
    const src = this.sources.find((s) => s.id === id);
    if (!src) return;
    chart.plot?.destroy();
    const t = this.trial;
    const rate = src.rate === 'analog' ? t.info.analogRate : t.info.pointRate;
    const cols = src.columns();
    const times = new Float64Array(cols[0].length);
    const t0 = this.origin();
    for (let i = 0; i < times.length; i++) times[i] = t0 + i / rate;
    const self = this;
    const opts = {
      width: Math.max(300, this.container.clientWidth - 20), height: 170,
      scales: { x: { time: false } },
      series: [{ label: 's' }, ...src.names.map((name, k) => ({
        label: name, stroke: COLOURS[k % COLOURS.length], width: 1, spanGaps: false,
      }))],
      axes: [{ stroke: '#aaa', grid: { stroke: '#333' } }, { stroke: '#aaa', grid: { stroke: '#333' }, label: src.unit }],
      hooks: {
        // zoom and resize move the time cursor too
        setScale: [() => self.placeCursor(chart)],
        draw: [() => self.placeCursor(chart)], // after the axes settled their size
      },
    };
    // NaN (invalid samples) as gaps
    const data = [times, ...cols.map((c) => Array.from(c, (v) => (Number.isNaN(v) ? null : v)))];
    chart.plot = new uPlot(opts, data, chart.plotBox);
    // the time cursor: a line over the plot moved without redrawing it
    chart.cursor = document.createElement('div');
    chart.cursor.className = 'time-cursor';
    chart.plot.over.appendChild(chart.cursor);
    this.placeCursor(chart);
    chart.plot.over.addEventListener('click', (e) => {
      if (e.detail > 1) return;
      const v = chart.plot.posToVal(e.offsetX, 'x');
      self.onSeek(v);
    });
  }

  // Every chart again (after a change of time base).
  redrawAll() {
    for (const c of this.charts) this.show(c, c.select.value);
  }

  placeCursor(chart) {
    if (!chart.plot || !chart.cursor) return;
    const x = chart.plot.valToPos(this.time, 'x');
    const width = chart.plot.bbox.width / uPlot.pxRatio;
    chart.cursor.style.display = x >= 0 && x <= width ? '' : 'none';
    chart.cursor.style.transform = `translateX(${x}px)`;
  }

  // Moves the cursor line to time (seconds, capture base).
  setTime(time) {
    this.time = time;
    for (const c of this.charts) this.placeCursor(c);
  }
}
