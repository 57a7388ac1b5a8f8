// What the parts of the page read alike from a StatusPoint (API.md).

/** The component residuals a status names ({name, label}), in the order of its ratios. */
export function componentResiduals(s) {
  return (s?.component_residuals ?? []).map(r => ({ name: String(r?.name ?? '?'), label: String(r?.label ?? '') }));
}
