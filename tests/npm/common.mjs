// Shared by the checks: compare decoded attribute arrays with the JSON dump written by
// tests/bake (name, count, components, tolerance, values in the codec's vertex order).
export function compareAttribute(label, want, got, components) {
  const errors = [];
  if (components !== want.components)
    errors.push(`${label} ${want.name}: ${components} components, expected ${want.components}`);
  if (got.length !== want.count * want.components)
    errors.push(`${label} ${want.name}: ${got.length / components} values, expected ${want.count}`);
  let worst = 0;
  for (let i = 0; i < Math.min(got.length, want.values.length); i++)
    worst = Math.max(worst, Math.abs(got[i] - want.values[i]));
  if (!(worst <= want.tolerance))
    errors.push(`${label} ${want.name}: max error ${worst} > tolerance ${want.tolerance}`);
  return { errors, worst };
}

export function finish(label, errors, notes) {
  for (const n of notes) console.log(`${label}: ${n}`);
  for (const e of errors) console.error(`${label}: FAIL ${e}`);
  console.log(`${label}: ${errors.length === 0 ? 'ok' : errors.length + ' failures'}`);
  process.exit(errors.length === 0 ? 0 : 1);
}
