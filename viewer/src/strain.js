// Strain of the robot's surface edges (a rod's segments) against rest.obj: e = |l / l0 - 1| per edge, and per vertex
// the mean or the maximum over its incident edges.

export function surfaceEdges(faces) {
  const seen = new Set();
  const edges = [];
  for (let f = 0; f < faces.length; f += 3) {
    for (let k = 0; k < 3; ++k) {
      const a = faces[f + k];
      const b = faces[f + ((k + 1) % 3)];
      const lo = Math.min(a, b);
      const hi = Math.max(a, b);
      const key = lo * 4294967296 + hi;
      if (!seen.has(key)) {
        seen.add(key);
        edges.push(lo, hi);
      }
    }
  }
  return new Uint32Array(edges);
}

function len(p, a, b) {
  const dx = p[3 * a] - p[3 * b];
  const dy = p[3 * a + 1] - p[3 * b + 1];
  const dz = p[3 * a + 2] - p[3 * b + 2];
  return Math.sqrt(dx * dx + dy * dy + dz * dz);
}

export class Strain {
  // A rod (no faces) measures the stretch of its segments, `lines` (index pairs).
  constructor(restPositions, faces, lines) {
    this.edges = faces.length || !lines ? surfaceEdges(faces) : Uint32Array.from(lines);
    const ne = this.edges.length / 2;
    this.rest = new Float32Array(ne);
    for (let e = 0; e < ne; ++e) this.rest[e] = len(restPositions, this.edges[2 * e], this.edges[2 * e + 1]);
    this.vertexCount = restPositions.length / 3;
    this.degree = new Uint32Array(this.vertexCount);
    for (let e = 0; e < this.edges.length; ++e) this.degree[this.edges[e]]++;
    this.edge = new Float32Array(ne);
    this.vertexMean = new Float32Array(this.vertexCount);
    this.vertexMax = new Float32Array(this.vertexCount);
  }
  // Updates edge, vertexMean and vertexMax from positions; returns the largest edge strain.
  update(positions) {
    const { edges, rest, edge, vertexMean, vertexMax, degree } = this;
    vertexMean.fill(0);
    vertexMax.fill(0);
    let maxE = 0;
    for (let e = 0; e < rest.length; ++e) {
      const a = edges[2 * e];
      const b = edges[2 * e + 1];
      const s = rest[e] > 0 ? Math.abs(len(positions, a, b) / rest[e] - 1) : 0;
      edge[e] = s;
      if (s > maxE) maxE = s;
      vertexMean[a] += s;
      vertexMean[b] += s;
      if (s > vertexMax[a]) vertexMax[a] = s;
      if (s > vertexMax[b]) vertexMax[b] = s;
    }
    for (let v = 0; v < vertexMean.length; ++v) if (degree[v]) vertexMean[v] /= degree[v];
    return maxE;
  }
}
