// TypeScript consumer, type-checked with `tsc --strict --noEmit` against the installed package.
import { canopyPreset, glidePerformance, type CanopySpec, type GlidePerformance } from 'parafoil-planner';
import initWeb, * as web from 'parafoil-planner/web';

const spec: CanopySpec = canopyPreset('parafoil-1');
const perf: GlidePerformance = glidePerformance(spec);
const angle: number = perf.glide_angle_deg;
const radius: number = perf.min_turn_radius_m;
const name: string | undefined = spec.name;

// The web build exposes an async initialiser taking the module or its bytes.
const ready: Promise<unknown> = initWeb({ module_or_path: new Uint8Array(0) });
const webPerf: GlidePerformance = web.glidePerformance(web.canopyPreset('x-38'));

// @ts-expect-error: glidePerformance needs a CanopySpec, not a number.
glidePerformance(42);

export { angle, radius, name, ready, webPerf };
