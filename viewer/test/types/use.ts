// Compiled by viewer_js_api with tsc --noEmit --strict: the library's types
// (viewer/js/c3d.d.ts) describe what a user writes.
import { open, init, C3DError, type C3DFile, type Plate } from '../../js/c3d.js';

async function summary(bytes: Uint8Array): Promise<string> {
  const t: C3DFile = await open(bytes, { forces: 'point', residuals: false });
  const first: Float32Array = t.points.data.subarray(0, 3);
  const fz: number | undefined = t.plates[0]?.forces?.force[2];
  const rate = t.param('POINT:RATE')?.values[0];
  const plates: Plate[] = t.plates.filter((p) => !p.error);
  const lib = await init();
  const again = lib.open(bytes.buffer as ArrayBuffer, { strict: true });
  return `${t.info.frames} ${first[0]} ${fz} ${rate} ${plates.length} ${again.events.map((e) => e.label)}`;
}

summary(new Uint8Array(0)).catch((e: unknown) => {
  if (e instanceof C3DError) console.log(e.code, e.offset, e.parameter);
});
