// libc3d for JavaScript: the C library compiled to WebAssembly (c3d_wasm.c,
// built by `make viewer`) behind one call, open(bytes).  Everything the
// result holds is copied out of the module's memory, so the result is a
// plain object that needs no closing; the handle is closed before open
// returns.  Works in Node >= 18 and in browsers.
import createC3DModule from './c3d_wasm.cjs';

const TYPES = { '-1': 'char', 1: 'byte', 2: 'int16', 4: 'float' };
const PROCESSORS = { 84: 'intel', 85: 'dec', 86: 'mips' };

// The order of c3dw_info's array (viewer/wasm/c3d_wasm.c).
const INFO_FIELDS = [
  'processor', 'storage', 'analogFormat', 'points', 'analogChannels',
  'samplesPerFrame', 'frames', 'framesDeclared', 'firstFrame', 'lastFrame',
  'pointRate', 'analogRate', 'pointScale', 'genScale', 'parameterBlock',
  'parameterBlocks', 'dataStart', 'forcePlates', 'events', 'fileSize',
];
// The order of c3dw_header's array.
const HEADER_FIELDS = [
  'parameterBlock', 'key', 'points', 'analogWords', 'firstFrame', 'lastFrame',
  'maxGap', 'scale', 'dataStart', 'analogPerFrame', 'frameRate',
  'labelRangeKey', 'labelRangeBlock', 'eventLabelKey', 'eventCount',
];

export class C3DError extends Error {
  constructor(message, code, offset, parameter) {
    super(message);
    this.name = 'C3DError';
    this.code = code;
    this.offset = offset;
    this.parameter = parameter;
  }
}

let modulePromise = null;
const utf8 = new TextDecoder('utf-8', { fatal: true });

/** Loads the WebAssembly module once; resolves to an object with open(). */
export function init() {
  if (!modulePromise) modulePromise = createC3DModule().then((m) => new Library(m));
  return modulePromise;
}

/** Opens a C3D file held in bytes (Uint8Array, ArrayBuffer or Buffer). */
export async function open(bytes, options = {}) {
  return (await init()).open(bytes, options);
}

class Library {
  constructor(mod) {
    this.m = mod;
    this.scratch = mod._c3dw_alloc(64 * 8);
  }

  f64(ptr, n) { return new Float64Array(this.m.HEAPU8.buffer, ptr, n); }
  u32(ptr, n) { return new Uint32Array(this.m.HEAPU8.buffer, ptr, n); }
  // UTF-8, or Latin-1 for bytes that are not UTF-8 (as c3dtool reads them)
  str(ptr) {
    if (!ptr) return '';
    const heap = this.m.HEAPU8;
    let end = ptr;
    while (heap[end] !== 0) end++;
    const bytes = heap.subarray(ptr, end);
    try {
      return utf8.decode(bytes);
    } catch {
      let text = '';
      for (let i = 0; i < bytes.length; i += 4096) text += String.fromCharCode(...bytes.subarray(i, i + 4096));
      return text;
    }
  }
  scratchDoubles(n) { return Array.from(this.f64(this.scratch, n)); }

  /**
   * options.strict: refuse files the library would repair.
   * options.forces: 'analog' (default, one sample per analog sample),
   * 'point' (one per frame) or false (plate geometry only).
   * options.residuals / options.analogRaw: false leaves those arrays
   * empty (less memory and time for a large file).
   */
  open(bytes, options = {}) {
    const m = this.m;
    const data = toUint8Array(bytes);
    this.reserve(data.length);
    const buf = m._c3dw_alloc(data.length);
    if (!buf) throw new C3DError('out of memory', 'NOMEM', 0, '');
    m.HEAPU8.set(data, buf);
    const h = m._c3dw_open(buf, data.length, options.strict ? 1 : 0);
    m._c3dw_dealloc(buf); // the library keeps no pointer into the bytes
    if (!h) throw new C3DError('out of memory', 'NOMEM', 0, '');
    try {
      const status = m._c3dw_status(h);
      if (status !== 0) {
        throw new C3DError(this.str(m._c3dw_error_message(h)) || this.str(m._c3dw_strerror(status)),
          status, m._c3dw_error_offset(h), this.str(m._c3dw_error_param(h)));
      }
      return this.read(h, options);
    } finally {
      m._c3dw_close(h);
    }
  }

  // Grows the module's memory once to what an open of n bytes uses (the
  // bytes, the decoded arrays, about 4 n in all) instead of in many steps
  // during the open: each step costs a copy (900 ms for a 107 MB file).
  reserve(n) {
    const m = this.m;
    const want = Math.min(4 * n + (16 << 20), 2 ** 31 - (64 << 20));
    if (m.HEAPU8.length >= want) return;
    const p = m._c3dw_alloc(want);
    if (p) m._c3dw_dealloc(p);
  }

  read(h, options) {
    const info = this.info(h);
    const parameters = this.parameters(h);
    const groups = this.groups(h, parameters);
    const file = {
      info,
      header: this.header(h),
      groups,
      parameters,
      points: this.points(h, info, options.residuals !== false),
      analog: this.analog(h, info, options.analogRaw !== false),
      events: this.events(h),
      timeOrigin: { capture: this.m._c3dw_time_origin(h, 0), trial: this.m._c3dw_time_origin(h, 1) },
      diagnostics: this.diagnostics(h),
      plates: this.plates(h, info, options.forces === undefined ? 'analog' : options.forces),
    };
    const byName = new Map();
    for (const p of parameters) {
      const key = `${p.group}:${p.name}`.toUpperCase();
      if (!byName.has(key)) byName.set(key, p);
    }
    // GROUP:NAME, case-insensitive; undefined when absent.
    file.param = (name) => byName.get(String(name).toUpperCase());
    return file;
  }

  info(h) {
    this.m._c3dw_info(h, this.scratch);
    const v = this.scratchDoubles(INFO_FIELDS.length);
    const info = {};
    INFO_FIELDS.forEach((k, i) => { info[k] = v[i]; });
    info.processor = PROCESSORS[info.processor] || String(info.processor);
    info.storage = info.storage === 2 ? 'float' : 'integer';
    info.analogFormat = info.analogFormat === 1 ? 'unsigned' : 'signed';
    return info;
  }

  header(h) {
    this.m._c3dw_header(h, this.scratch);
    const v = this.scratchDoubles(HEADER_FIELDS.length);
    const header = {};
    HEADER_FIELDS.forEach((k, i) => { header[k] = v[i]; });
    return header;
  }

  parameters(h) {
    const m = this.m;
    const n = m._c3dw_param_count(h);
    const out = [];
    for (let i = 0; i < n; i++) {
      m._c3dw_param_shape(h, i, this.scratch);
      const s = this.scratchDoubles(11);
      const type = TYPES[s[2]] || String(s[2]);
      const dims = s.slice(4, 4 + s[3]);
      const count = m._c3dw_param_elements(h, i);
      let values;
      if (type === 'char') {
        values = [];
        for (let k = 0; k < count; k++) values.push(this.str(m._c3dw_param_string(h, i, k)));
      } else {
        const p = m._c3dw_alloc(Math.max(count, 1) * 8);
        m._c3dw_param_numbers(h, i, p, count);
        values = Array.from(this.f64(p, count));
        m._c3dw_dealloc(p);
      }
      out.push({
        group: this.str(m._c3dw_param_group_name(h, i)),
        name: this.str(m._c3dw_param_name(h, i)),
        description: this.str(m._c3dw_param_description(h, i)),
        groupId: s[0], locked: s[1] !== 0, type, dims, values,
      });
    }
    return out;
  }

  groups(h, parameters) {
    const m = this.m;
    const n = m._c3dw_group_count(h);
    const out = [];
    for (let i = 0; i < n; i++) {
      const id = m._c3dw_group_id(h, i);
      out.push({
        name: this.str(m._c3dw_group_name(h, i)),
        description: this.str(m._c3dw_group_description(h, i)),
        id, locked: m._c3dw_group_locked(h, i) !== 0,
        parameters: parameters.filter((p) => p.groupId === id),
      });
    }
    return out;
  }

  points(h, info, withResiduals) {
    const m = this.m;
    const n = info.points;
    const labels = [], descriptions = [], kinds = [], units = [];
    for (let i = 0; i < n; i++) {
      labels.push(this.str(m._c3dw_point_label(h, i)));
      descriptions.push(this.str(m._c3dw_point_description(h, i)));
      kinds.push(this.str(m._c3dw_point_kind(h, i)));
      units.push(this.str(m._c3dw_point_unit(h, i)));
    }
    const count = info.frames * n;
    const xyz = m._c3dw_points(h);
    const res = xyz && withResiduals ? m._c3dw_residuals(h) : 0;
    return {
      labels, descriptions, kinds, units,
      unit: this.str(m._c3dw_point_units(h)),
      // [frame][point][xyz], NaN for invalid points
      data: xyz ? new Float32Array(m.HEAPU8.buffer, xyz, count * 3).slice() : new Float32Array(0),
      // [frame][point], -1 for invalid points
      residuals: res ? new Float32Array(m.HEAPU8.buffer, res, count).slice() : new Float32Array(0),
    };
  }

  analog(h, info, withRaw) {
    const m = this.m;
    const n = info.analogChannels;
    const labels = [], descriptions = [], units = [];
    for (let i = 0; i < n; i++) {
      labels.push(this.str(m._c3dw_analog_label(h, i)));
      descriptions.push(this.str(m._c3dw_analog_description(h, i)));
      units.push(this.str(m._c3dw_analog_unit(h, i)));
    }
    const samples = m._c3dw_analog_samples(h);
    const stored = m._c3dw_analog_raw(h);
    const raw = withRaw ? stored : 0;
    const phys = stored ? m._c3dw_analog_physical(h) : 0;
    return {
      labels, descriptions, units, samples,
      // [sample][channel]
      raw: raw ? new Float32Array(m.HEAPU8.buffer, raw, samples * n).slice() : new Float32Array(0),
      physical: phys ? new Float64Array(m.HEAPU8.buffer, phys, samples * n).slice() : new Float64Array(0),
    };
  }

  events(h) {
    const m = this.m;
    const n = m._c3dw_event_count(h);
    const strings = this.scratch + 16 * 8;
    const out = [];
    for (let i = 0; i < n; i++) {
      if (m._c3dw_event(h, i, this.scratch, strings) !== 0) continue;
      const v = this.scratchDoubles(6);
      const s = Array.from(this.u32(strings, 4), (p) => this.str(p));
      out.push({
        source: v[0] === 0 ? 'header' : 'parameter',
        label: s[0], context: s[1], description: s[2], subject: s[3],
        time: v[1], frame: v[2], iconId: v[3], status: v[4], captureTime: v[5],
      });
    }
    return out;
  }

  diagnostics(h) {
    const m = this.m;
    const n = m._c3dw_diagnostic_count(h);
    const msg = this.scratch + 16 * 8;
    const name = msg + 4;
    const out = [];
    for (let i = 0; i < n; i++) {
      if (m._c3dw_diagnostic(h, i, this.scratch, msg, name) !== 0) continue;
      const v = this.scratchDoubles(2);
      const [mp, np] = this.u32(msg, 2);
      out.push({ code: v[0], name: this.str(np), offset: v[1], message: this.str(mp) });
    }
    return out;
  }

  plates(h, info, forces) {
    const m = this.m;
    const n = m._c3dw_plate_count(h);
    const out = [];
    for (let i = 0; i < n; i++) {
      const status = m._c3dw_plate(h, i, this.scratch);
      if (status !== 0) {
        out.push({ plate: i + 1, error: this.str(m._c3dw_plate_error(h)) || this.str(m._c3dw_strerror(status)) });
        continue;
      }
      const v = this.scratchDoubles(39);
      const triples = (a, k) => Array.from({ length: k }, (_, j) => a.slice(j * 3, j * 3 + 3));
      const plate = {
        plate: i + 1,
        type: v[0],
        channels: v.slice(2, 2 + v[1]),           // 0-based analog channels
        corners: triples(v.slice(14, 26), 4),
        origin: v.slice(26, 29),
        originRepaired: v[29] !== 0,
        centre: v.slice(30, 33),
        axes: triples(v.slice(33, 42), 3),
      };
      if (forces) {
        const r = this.plateForces(h, i, forces === 'point', forces === 'point' ? info.frames : info.samplesPerFrame * info.frames);
        if (r.error) plate.error = r.error;
        else plate.forces = r;
      }
      out.push(plate);
    }
    return out;
  }

  plateForces(h, plate, pointRate, n) {
    const m = this.m;
    const p = m._c3dw_alloc(Math.max(n, 1) * 13 * 8);
    if (!p) return { error: 'out of memory' };
    try {
      const status = m._c3dw_plate_forces(h, plate, pointRate ? 1 : 0, 0, n, p);
      if (status !== 0) return { error: this.str(m._c3dw_plate_error(h)) || this.str(m._c3dw_strerror(status)) };
      const all = this.f64(p, n * 13);
      const r = {
        rate: pointRate ? 'point' : 'analog', samples: n,
        force: new Float64Array(n * 3), moment: new Float64Array(n * 3),
        momentLab: new Float64Array(n * 3), cop: new Float64Array(n * 3),
        freeMoment: new Float64Array(n),
      };
      for (let s = 0; s < n; s++) {
        const o = s * 13;
        for (let a = 0; a < 3; a++) {
          r.force[s * 3 + a] = all[o + a];
          r.moment[s * 3 + a] = all[o + 3 + a];
          r.momentLab[s * 3 + a] = all[o + 6 + a];
          r.cop[s * 3 + a] = all[o + 9 + a];
        }
        r.freeMoment[s] = all[o + 12];
      }
      return r;
    } finally {
      m._c3dw_dealloc(p);
    }
  }
}

function toUint8Array(bytes) {
  if (bytes instanceof Uint8Array) return bytes;
  if (bytes instanceof ArrayBuffer) return new Uint8Array(bytes);
  if (ArrayBuffer.isView(bytes)) return new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  throw new TypeError('open: bytes must be a Uint8Array, ArrayBuffer or Buffer');
}
