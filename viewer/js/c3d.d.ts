// Types of libc3d's JS library (c3d.js).

export interface Info {
  processor: 'intel' | 'dec' | 'mips' | string;
  storage: 'integer' | 'float';
  analogFormat: 'signed' | 'unsigned';
  points: number;
  analogChannels: number;
  samplesPerFrame: number;
  frames: number;
  framesDeclared: number;
  firstFrame: number;
  lastFrame: number;
  pointRate: number;
  analogRate: number;
  pointScale: number;
  genScale: number;
  parameterBlock: number;
  parameterBlocks: number;
  dataStart: number;
  forcePlates: number;
  events: number;
  fileSize: number;
}

export interface Header {
  parameterBlock: number; key: number; points: number; analogWords: number;
  firstFrame: number; lastFrame: number; maxGap: number; scale: number;
  dataStart: number; analogPerFrame: number; frameRate: number;
  labelRangeKey: number; labelRangeBlock: number; eventLabelKey: number;
  eventCount: number;
}

export interface Parameter {
  group: string;
  name: string;
  description: string;
  groupId: number;
  locked: boolean;
  type: 'char' | 'byte' | 'int16' | 'float';
  dims: number[];
  /** strings for char parameters (trailing spaces removed), numbers otherwise */
  values: string[] | number[];
}

export interface Group {
  name: string;
  description: string;
  id: number;
  locked: boolean;
  parameters: Parameter[];
}

export interface Points {
  labels: string[];
  descriptions: string[];
  /** 'marker', 'angle', 'force', 'moment', 'power', 'scalar', 'other' */
  kinds: string[];
  units: string[];
  /** POINT:UNITS */
  unit: string;
  /** [frame][point][xyz]; NaN for invalid points */
  data: Float32Array;
  /** [frame][point]; -1 for invalid points */
  residuals: Float32Array;
}

export interface Analog {
  labels: string[];
  descriptions: string[];
  units: string[];
  /** samples per channel (frames x samples per frame) */
  samples: number;
  /** [sample][channel], as stored */
  raw: Float32Array;
  /** [sample][channel], (raw - OFFSET) x SCALE x GEN_SCALE */
  physical: Float64Array;
}

export interface Event {
  source: 'header' | 'parameter';
  label: string;
  context: string;
  description: string;
  subject: string;
  /** seconds as stored */
  time: number;
  /** frame in the file's own numbering */
  frame: number;
  iconId: number;
  status: number;
  /** seconds in capture time (frame n at (n - 1) / POINT:RATE) */
  captureTime: number;
}

export interface Diagnostic {
  code: number;
  name: string;
  offset: number;
  message: string;
}

export interface PlateForces {
  rate: 'analog' | 'point';
  samples: number;
  /** [sample][xyz] ground reaction, N, lab frame */
  force: Float64Array;
  /** [sample][xyz] about the plate origin, lab axes, N x POINT:UNITS */
  moment: Float64Array;
  /** [sample][xyz] about the lab origin */
  momentLab: Float64Array;
  /** [sample][xyz] centre of pressure, POINT:UNITS; NaN when unloaded */
  cop: Float64Array;
  /** [sample] free moment about the surface normal */
  freeMoment: Float64Array;
}

export interface Plate {
  /** 1-based */
  plate: number;
  /** set when the plate cannot be computed (the other fields then absent) */
  error?: string;
  type?: number;
  /** 0-based analog channels */
  channels?: number[];
  corners?: number[][];
  origin?: number[];
  originRepaired?: boolean;
  centre?: number[];
  axes?: number[][];
  forces?: PlateForces;
}

export interface C3DFile {
  info: Info;
  header: Header;
  groups: Group[];
  parameters: Parameter[];
  points: Points;
  analog: Analog;
  events: Event[];
  timeOrigin: { capture: number; trial: number };
  diagnostics: Diagnostic[];
  plates: Plate[];
  /** 'GROUP:NAME', case-insensitive */
  param(name: string): Parameter | undefined;
}

export interface OpenOptions {
  /** refuse a file the library would repair */
  strict?: boolean;
  /** rate of the plate outputs, or false for none (default 'analog') */
  forces?: 'analog' | 'point' | false;
  /** false: points.residuals left empty */
  residuals?: boolean;
  /** false: analog.raw left empty (physical values still there) */
  analogRaw?: boolean;
}

export class C3DError extends Error {
  code: number | string;
  offset: number;
  parameter: string;
}

export interface Library {
  open(bytes: Uint8Array | ArrayBuffer | ArrayBufferView, options?: OpenOptions): C3DFile;
}

/** Loads the WebAssembly module once. */
export function init(): Promise<Library>;
/** Opens a C3D file held in memory. */
export function open(bytes: Uint8Array | ArrayBuffer | ArrayBufferView, options?: OpenOptions): Promise<C3DFile>;
