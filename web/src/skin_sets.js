// Skin influences beyond the first set (glTF JOINTS_n / WEIGHTS_n, n >= 1; docs/animation.md
// "Web viewer"). three's GLTFLoader loads set 0 as skinIndex / skinWeight and set n as the
// lowercased joints_n / weights_n, then normalises set 0 alone (SkinnedMesh.normalizeSkinWeights):
// a vertex whose weights span sets would lose the other sets' share, and one weighted only by
// set 1 would become (1, 0, 0, 0). lib/anim's NormalizeInfluences (pose_vertices.h) normalises
// over every set, and this module does the same, so the viewer poses as the reference renderer.
// The toon shader adds sets 1 .. ST_SKIN_SETS - 1 (materials.js).

// Sets the toon shader reads (16 influences); further sets would be ignored, so a file with
// more is refused by the page (skinSetCount's caller).
export const MAX_SKIN_SETS = 4;

// How many consecutive sets the geometry has (1 when only skinIndex / skinWeight; 0 unskinned).
export function skinSetCount(geometry) {
  const a = geometry.attributes;
  if (!a.skinIndex || !a.skinWeight) return 0;
  let k = 1;
  while (a[`joints_${k}`] && a[`weights_${k}`]) k++;
  return k;
}

// The (joints, weights) attributes of set k (0: three's skinIndex / skinWeight).
export function skinSet(geometry, k) {
  const a = geometry.attributes;
  return k === 0 ? [a.skinIndex, a.skinWeight] : [a[`joints_${k}`], a[`weights_${k}`]];
}

// Every vertex's weights over all its sets scaled to sum 1 (all zero: weight 1 on set 0's
// first joint, three's own fallback; the bake refuses such files, so it only guards).
export function normalizeAllSkinSets(geometry) {
  const sets = [];
  for (let k = 0; k < skinSetCount(geometry); k++) sets.push(skinSet(geometry, k)[1]);
  if (sets.length === 0) return;
  const n = sets[0].count;
  for (let i = 0; i < n; i++) {
    let sum = 0;
    for (const w of sets) for (let c = 0; c < 4; c++) sum += w.getComponent(i, c);
    const scale = sum > 0 ? 1 / sum : 0;
    for (const [k, w] of sets.entries())
      for (let c = 0; c < 4; c++) w.setComponent(i, c, sum > 0 ? w.getComponent(i, c) * scale : k === 0 && c === 0 ? 1 : 0);
  }
  for (const w of sets) w.needsUpdate = true;
}

// GLTFLoader calls normalizeSkinWeights on every SkinnedMesh it builds: install the all-sets
// rule in its place (before any file is parsed).
export function installSkinSetNormalization(THREE) {
  THREE.SkinnedMesh.prototype.normalizeSkinWeights = function normalizeSkinWeights() {
    normalizeAllSkinSets(this.geometry);
  };
}
