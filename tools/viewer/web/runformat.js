// What the run file's format_version changes for the page (docs/RUN_FILE.md, "Versions").
// Node imports this module too (the tests).

// The slot (0-based, in the neighbourhood's order) of a neuron's one adapted connection
// as a field's `weights` stores it under the adapted_slot encoding, or -1 for none.
// Versions 1 and 2: int8, the slot itself, -1 for none. Version 3 on: unsigned (uint8
// when the neighbourhood's n slots satisfy n + 1 <= 256, else uint16), 0 for none and
// k >= 1 for the connection from neighbour i_k, that is slot k - 1.
export function adaptedSlot(stored, formatVersion) {
  const v = Number(stored);
  if (formatVersion >= 3) return v === 0 ? -1 : v - 1;
  return v < 0 ? -1 : v;
}
