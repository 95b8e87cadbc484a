// Bits per mesh as a bar chart (I-meshes darker), the shown frame highlighted; a click seeks.
export class BitsChart {
  constructor(canvas, onSeek) {
    this.canvas = canvas;
    this.bits = [];
    this.intra = [];
    this.current = -1;
    canvas.addEventListener('click', (event) => {
      if (!this.bits.length) return;
      const rect = canvas.getBoundingClientRect();
      onSeek(Math.min(this.bits.length - 1, Math.floor(((event.clientX - rect.left) / rect.width) * this.bits.length)));
    });
    new ResizeObserver(() => this.draw(this.current)).observe(canvas);
  }

  // bits[k] and intra[k] of every output frame.
  set(bits, intra) {
    this.bits = bits;
    this.intra = intra;
    this.draw(0);
  }

  draw(current) {
    this.current = current;
    const canvas = this.canvas;
    const ratio = window.devicePixelRatio || 1;
    canvas.width = Math.max(1, Math.round(canvas.clientWidth * ratio));
    canvas.height = Math.max(1, Math.round(canvas.clientHeight * ratio));
    const g = canvas.getContext('2d');
    g.setTransform(ratio, 0, 0, ratio, 0, 0);
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    g.clearRect(0, 0, w, h);
    const n = this.bits.length;
    if (n === 0) return;
    const top = 16;
    const max = Math.max(...this.bits);
    const barWidth = w / n;
    for (let k = 0; k < n; k++) {
      const barHeight = ((h - top - 2) * this.bits[k]) / max;
      g.fillStyle = k === current ? '#faba39' : this.intra[k] ? '#2f5fb3' : '#6f9ef5';
      g.fillRect(k * barWidth + 0.5, h - barHeight, Math.max(barWidth - 1, 1), barHeight);
    }
    g.fillStyle = '#aaa';
    g.font = '11px system-ui, sans-serif';
    const kbit = (b) => `${(b / 1000).toFixed(b < 10000 ? 2 : 1)} kbit`;
    g.fillText(`bits per mesh (I-meshes dark): max ${kbit(max)}${current >= 0 ? `, frame ${current}: ${kbit(this.bits[current])}` : ''}`, 2, 11);
  }
}
