// Sticks between markers: the Plug-in Gait segments (lower body, and the
// upper body when its markers are there) or the user's own link list.
const PIG_SIDE = [
  ['ASI', 'THI'], ['THI', 'KNE'], ['KNE', 'TIB'], ['TIB', 'ANK'], ['ANK', 'HEE'],
  ['HEE', 'TOE'], ['ANK', 'TOE'], ['ASI', 'PSI'],
  ['SHO', 'ELB'], ['ELB', 'WRA'], ['ELB', 'WRB'], ['WRA', 'WRB'], ['WRA', 'FIN'],
  ['FHD', 'BHD'],
];
const PIG_MIDDLE = [
  ['LASI', 'RASI'], ['LPSI', 'RPSI'], ['LASI', 'SACR'], ['RASI', 'SACR'],
  ['LFHD', 'RFHD'], ['LBHD', 'RBHD'], ['C7', 'T10'], ['CLAV', 'STRN'],
  ['C7', 'LSHO'], ['C7', 'RSHO'], ['CLAV', 'LSHO'], ['CLAV', 'RSHO'], ['T10', 'RBAK'],
];

export const PLUG_IN_GAIT = [
  ...PIG_MIDDLE,
  ...PIG_SIDE.flatMap(([a, b]) => [['L' + a, 'L' + b], ['R' + a, 'R' + b]]),
];

// A label without its subject prefix ("Subject:LASI" -> "LASI"), upper case.
function bare(label) {
  const i = label.lastIndexOf(':');
  return (i >= 0 ? label.slice(i + 1) : label).trim().toUpperCase();
}

// Pairs of point indices for pairs of names, names missing from the file dropped.
export function resolveLinks(labels, pairs) {
  const index = new Map();
  labels.forEach((l, i) => {
    const k = bare(l);
    if (!index.has(k)) index.set(k, i);
  });
  const out = [];
  for (const [a, b] of pairs) {
    const ia = index.get(a.toUpperCase()), ib = index.get(b.toUpperCase());
    if (ia !== undefined && ib !== undefined) out.push([ia, ib]);
  }
  return out;
}

// "A-B, C-D" or one pair a line -> [['A','B'], ['C','D']]
export function parseLinkList(text) {
  return text.split(/[,;\n]+/).map((s) => s.trim()).filter(Boolean)
    .map((s) => s.split(/\s*[-\s]\s*/)).filter((p) => p.length === 2 && p[0] && p[1]);
}
