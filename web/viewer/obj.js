// The vertex positions of OBJ frames ("v x y z" lines, in file order), for the comparison with
// the decoded frames.
export function objPositions(text, name) {
  const values = [];
  for (const line of text.split(/\r\n|\r|\n/)) {
    if (!line.startsWith('v ') && !line.startsWith('v\t')) continue;
    const parts = line.trim().split(/\s+/);
    if (parts.length < 4) throw new Error(`${name}: a vertex line without three coordinates: "${line.slice(0, 60)}"`);
    for (let c = 1; c <= 3; c++) {
      const value = Number(parts[c]);
      if (!Number.isFinite(value)) throw new Error(`${name}: "${parts[c]}" is not a coordinate`);
      values.push(value);
    }
  }
  if (values.length === 0) throw new Error(`${name}: no vertices`);
  return new Float32Array(values);
}

// Files in the order of the numbers in their names (f_9.obj before f_10.obj).
export function naturalOrder(files) {
  return [...files].sort((a, b) => a.name.localeCompare(b.name, undefined, { numeric: true }));
}
