#include "report.h"

#include <algorithm>
#include <cmath>

namespace d3dmc::enc {

namespace {

double share(double part, double whole) { return whole > 0 ? 100.0 * part / whole : 0; }

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char text[40];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

// "first", "connectivity", "gom" or "cost", with the J of both choices where the intra switch weighed them.
std::string intra_text(const MeshStats& m) {
  char text[120];
  if (!m.intra_weighed) return intra_reason_name(m.intra_reason);
  std::snprintf(text, sizeof text, "%s (J intra %.6g %s inter %.6g)", m.intra ? "cost" : "weighed", m.cost_intra,
                m.intra ? "<" : ">=", m.cost_inter);
  return text;
}

// The I-meshes by reason, "first 1, cost 2".
std::string intra_counts(const EncodeResult& result, const char* separator) {
  std::string out;
  for (IntraReason r : {IntraReason::first, IntraReason::connectivity, IntraReason::gom_length, IntraReason::cost}) {
    size_t n = 0;
    for (const MeshStats& m : result.meshes) n += m.intra && m.intra_reason == r;
    if (n == 0) continue;
    if (!out.empty()) out += separator;
    out += std::string(intra_reason_name(r)) + " " + std::to_string(n);
  }
  return out;
}

}  // namespace

SequenceTotals totals(const EncodeResult& result, const EncoderConfig& config) {
  SequenceTotals t;
  for (const MeshStats& m : result.meshes) {
    t.bytes += m.bytes;
    t.bits_intra += m.bits_intra;
    t.bits_header += m.bits_header;
    t.bits_structure += m.bits_structure;
    t.bits_modes += m.bits_modes;
    t.bits_vectors += m.bits_vectors;
    t.leaf_cells += m.leaf_cells;
    t.zero_cells += m.zero_cells;
    for (int k = 0; k < 4; ++k) t.mode_cells[k] += m.mode_cells[k];
    t.temporal_meshes += m.temporal_weight != 0;
    t.lattice_meshes += m.mesh_lattice;
    if (!m.intra) ++t.quant_bits_meshes[m.mv_quant_bits];
  }
  // The stream header and end_of_stream belong to no mesh.
  t.bits_header += 8.0 * double(result.stream_bytes - t.bytes);
  t.bytes = result.stream_bytes;
  t.bpvf = result_bpvf(result);
  t.kbps = result_kbps(result, config);
  t.mean_error = result_mean_error(result);
  return t;
}

void print_report(std::FILE* out, const EncodeResult& result, const EncoderConfig& config, bool per_mesh) {
  if (per_mesh)
    for (const MeshStats& m : result.meshes) {
      if (m.intra)
        std::fprintf(out, "mesh %5u  I  %8llu bytes  order %s (%llu bytes)  d_m %.6g  intra: %s\n", m.mesh_index,
                     (unsigned long long)m.bytes, intra_order_mode_name(m.order_mode), (unsigned long long)m.order_bytes,
                     m.mean_error, intra_text(m).c_str());
      else
        std::fprintf(out, "mesh %5u  P%s %8llu bytes  q %2d  cells %u (zero %u, direct %u, mean %u, trilinear %u, predicted %u)  d_m %.6g%s%s\n",
                     m.mesh_index, m.mesh_lattice ? (m.temporal_weight != 0 ? "tg" : "g ") : m.temporal_weight != 0 ? "t " : "  ", (unsigned long long)m.bytes, m.mv_quant_bits,
                     m.leaf_cells, m.zero_cells, m.mode_cells[0], m.mode_cells[1], m.mode_cells[2], m.mode_cells[3],
                     m.mean_error, m.intra_weighed ? "  intra: " : "", m.intra_weighed ? intra_text(m).c_str() : "");
    }
  const SequenceTotals t = totals(result, config);
  const double bits = 8.0 * double(t.bytes);
  std::fprintf(out, "%zu frames x %zu vertices: %llu bytes, %.4f bpvf, %.2f kbit/s at %u ticks/s\n",
               result.meshes.size(), size_t(result.meshes[0].vertex_count), (unsigned long long)t.bytes, t.bpvf,
               t.kbps, config.time_scale);
  size_t weighed = 0;
  for (const MeshStats& m : result.meshes) weighed += m.intra_weighed;
  std::fprintf(out, "  I-meshes: %s", intra_counts(result, ", ").c_str());
  if (weighed > 0) std::fprintf(out, " (the intra switch weighed %zu meshes)", weighed);
  std::fprintf(out, "\n");
  std::fprintf(out, "  bits: intra %.1f%%, headers %.1f%%, octree structure %.1f%%, modes %.1f%%, vectors %.1f%%\n",
               share(t.bits_intra, bits), share(t.bits_header, bits), share(t.bits_structure, bits),
               share(t.bits_modes, bits), share(t.bits_vectors, bits));
  if (t.leaf_cells > 0)
    std::fprintf(out, "  cells: %llu (zero %.1f%%, direct %.1f%%, mean %.1f%%, trilinear %.1f%%, predicted %.1f%%)\n",
                 (unsigned long long)t.leaf_cells, share(double(t.zero_cells), double(t.leaf_cells)),
                 share(double(t.mode_cells[0]), double(t.leaf_cells)), share(double(t.mode_cells[1]), double(t.leaf_cells)),
                 share(double(t.mode_cells[2]), double(t.leaf_cells)), share(double(t.mode_cells[3]), double(t.leaf_cells)));
  std::fprintf(out, "  tools: %s", tools_text(config.tools).c_str());
  if (config.tools.temporal_prediction)
    std::fprintf(out, " (temporal prediction in %llu P-meshes)", (unsigned long long)t.temporal_meshes);
  if (config.tools.mesh_lattice)
    std::fprintf(out, " (mesh lattice in %llu P-meshes)", (unsigned long long)t.lattice_meshes);
  std::fprintf(out, "\n");
  std::fprintf(out, "  quantization (P-meshes):");
  for (int b = kMinQuantBits; b <= kMaxQuantBitsV1_1; ++b)
    if (t.quant_bits_meshes[b]) std::fprintf(out, " %d bits x%llu", b, (unsigned long long)t.quant_bits_meshes[b]);
  std::fprintf(out, "\n  distortion: d_m %.6g", t.mean_error);
  if (result.quality_measured)
    std::fprintf(out, ", D_A %.6g, Hausdorff %.6g, KG %.6g, RMSE %.6g, max %.6g", result.quality.area_normalized,
                 result.quality.hausdorff, result.quality.karni_gotsman, result.quality.rmse, result.quality.max_error);
  std::fprintf(out, " (input units)\n");
}

void write_json(std::ostream& out, const EncodeResult& result, const EncoderConfig& config, double seconds,
                const TargetOutcome* target) {
  const SequenceTotals t = totals(result, config);
  out << "{\n  \"mode\": \"" << mode_name(config.mode) << "\",\n  \"tools\": \"" << tools_text(config.tools)
      << "\",\n  \"lambda\": " << json_number(config.lambda)
      << (target ? ",\n  \"target\": {\"kind\": \"" + std::string(target_name(target->target.kind)) +
                       "\", \"value\": " + json_number(target->target.value) + ", \"reached\": " +
                       json_number(target->reached) + ", \"lambda\": " + json_number(target->lambda) +
                       ", \"met\": " + (target->met ? "true" : "false") +
                       ", \"encodes\": " + std::to_string(target->encodes) + ", \"probes\": " +
                       std::to_string(target->probes) + ", \"probe_frames\": " + std::to_string(target->probe_frames) +
                       (target->steered ? ", \"steered\": true, \"mesh_lambda_low\": " + json_number(target->lambda_low) +
                                              ", \"mesh_lambda_high\": " + json_number(target->lambda_high)
                                        : std::string(", \"steered\": false")) +
                       "}"
                 : std::string())
      << ",\n  \"frames\": " << result.meshes.size() << ",\n  \"vertices\": " << result.meshes[0].vertex_count
      << ",\n  \"bytes\": " << t.bytes << ",\n  \"bpvf\": " << json_number(t.bpvf) << ",\n  \"kbps\": " << json_number(t.kbps)
      << ",\n  \"encode_seconds\": " << json_number(seconds) << ",\n  \"bits\": {\"intra\": " << json_number(t.bits_intra)
      << ", \"header\": " << json_number(t.bits_header) << ", \"structure\": " << json_number(t.bits_structure)
      << ", \"modes\": " << json_number(t.bits_modes) << ", \"vectors\": " << json_number(t.bits_vectors) << "},\n"
      << "  \"cells\": {\"leaf\": " << t.leaf_cells << ", \"zero\": " << t.zero_cells << ", \"direct\": " << t.mode_cells[0]
      << ", \"mean\": " << t.mode_cells[1] << ", \"trilinear\": " << t.mode_cells[2]
      << ", \"predicted\": " << t.mode_cells[3] << "},\n"
      << "  \"distortion\": {\"d_m\": " << json_number(t.mean_error);
  if (result.quality_measured)
    out << ", \"area_distance\": " << json_number(result.quality.area_normalized)
        << ", \"hausdorff\": " << json_number(result.quality.hausdorff)
        << ", \"karni_gotsman\": " << json_number(result.quality.karni_gotsman)
        << ", \"rmse\": " << json_number(result.quality.rmse) << ", \"max_error\": " << json_number(result.quality.max_error);
  size_t weighed = 0;
  for (const MeshStats& m : result.meshes) weighed += m.intra_weighed;
  out << "},\n  \"intra_switch\": " << (config.intra_switch ? "true" : "false") << ",\n  \"intra_meshes\": {";
  const char* separator = "";
  for (IntraReason r : {IntraReason::first, IntraReason::connectivity, IntraReason::gom_length, IntraReason::cost}) {
    size_t n = 0;
    for (const MeshStats& m : result.meshes) n += m.intra && m.intra_reason == r;
    out << separator << "\"" << intra_reason_name(r) << "\": " << n;
    separator = ", ";
  }
  out << "},\n  \"intra_weighed\": " << weighed << ",\n  \"meshes\": [\n";
  for (size_t i = 0; i < result.meshes.size(); ++i) {
    const MeshStats& m = result.meshes[i];
    out << "    {\"index\": " << m.mesh_index << ", \"type\": \"" << (m.intra ? "I" : "P") << "\"";
    if (m.intra) out << ", \"intra_reason\": \"" << intra_reason_name(m.intra_reason) << "\"";
    if (m.intra_weighed)
      out << ", \"intra_weighed\": {\"cost_intra\": " << json_number(m.cost_intra)
          << ", \"cost_inter\": " << json_number(m.cost_inter) << "}";
    if (m.lambda > 0) out << ", \"lambda\": " << json_number(m.lambda);
    out << ", \"bytes\": " << m.bytes
        << ", \"mv_quant_bits\": " << m.mv_quant_bits << ", \"cells\": " << m.leaf_cells << ", \"zero\": " << m.zero_cells
        << ", \"direct\": " << m.mode_cells[0] << ", \"mean\": " << m.mode_cells[1] << ", \"trilinear\": " << m.mode_cells[2]
        << ", \"predicted\": " << m.mode_cells[3] << ", \"temporal_prediction_weight\": " << m.temporal_weight
        << ", \"mesh_lattice\": " << (m.mesh_lattice ? 1 : 0)
        << ", \"bits_intra\": " << json_number(m.bits_intra) << ", \"bits_header\": " << json_number(m.bits_header)
        << ", \"bits_structure\": " << json_number(m.bits_structure) << ", \"bits_modes\": " << json_number(m.bits_modes)
        << ", \"bits_vectors\": " << json_number(m.bits_vectors) << ", \"order_bytes\": " << m.order_bytes
        << ", \"d_m\": " << json_number(m.mean_error) << ", \"max_error\": " << json_number(m.max_error) << "}"
        << (i + 1 < result.meshes.size() ? ",\n" : "\n");
  }
  out << "  ]\n}\n";
}

void write_csv(std::ostream& out, const EncodeResult& result) {
  // The per-mesh rows, then one "sequence" row of sums (counts, bytes, bits) and the sequence's
  // measures. Per-mesh Hausdorff and RMSE, and the area distance from the previous frame, come
  // with the quality measures (empty without them); D_A and KG are of the sequence only.
  out << "index,type,bytes,mv_quant_bits,cells,zero,direct,mean,trilinear,bits_intra,bits_header,bits_structure,"
         "bits_modes,bits_vectors,order_bytes,d_m,max_error,predicted,temporal_prediction_weight,mesh_lattice,"
         "hausdorff,rmse,area_from_previous,D_A,karni_gotsman,intra_reason\n";
  const metrics::SequenceMetrics& q = result.quality;
  auto per_frame = [&](const std::vector<double>& values, size_t i) {
    return result.quality_measured && i < values.size() ? json_number(values[i]) : std::string();
  };
  MeshStats sum;
  for (size_t i = 0; i < result.meshes.size(); ++i) {
    const MeshStats& m = result.meshes[i];
    out << m.mesh_index << "," << (m.intra ? "I" : "P") << "," << m.bytes << "," << m.mv_quant_bits << "," << m.leaf_cells
        << "," << m.zero_cells << "," << m.mode_cells[0] << "," << m.mode_cells[1] << "," << m.mode_cells[2] << ","
        << json_number(m.bits_intra) << "," << json_number(m.bits_header) << "," << json_number(m.bits_structure) << ","
        << json_number(m.bits_modes) << "," << json_number(m.bits_vectors) << "," << m.order_bytes << ","
        << json_number(m.mean_error) << "," << json_number(m.max_error) << "," << m.mode_cells[3] << ","
        << m.temporal_weight << "," << (m.mesh_lattice ? 1 : 0) << "," << per_frame(q.frame_hausdorff, i) << ","
        << per_frame(q.frame_rmse, i) << "," << (i > 0 ? per_frame(q.interval_area, i - 1) : std::string()) << ",,,"
        << intra_reason_name(m.intra_reason) << "\n";
    sum.bytes += m.bytes;
    sum.leaf_cells += m.leaf_cells;
    sum.zero_cells += m.zero_cells;
    for (int k = 0; k < 4; ++k) sum.mode_cells[k] += m.mode_cells[k];
    sum.bits_intra += m.bits_intra;
    sum.bits_header += m.bits_header;
    sum.bits_structure += m.bits_structure;
    sum.bits_modes += m.bits_modes;
    sum.bits_vectors += m.bits_vectors;
    sum.order_bytes += m.order_bytes;
    sum.mean_error += m.mean_error;
    sum.max_error = std::max(sum.max_error, m.max_error);
    sum.temporal_weight += m.temporal_weight > 0 ? 1 : 0;
    sum.mesh_lattice = sum.mesh_lattice || m.mesh_lattice;
  }
  const size_t n = result.meshes.size();
  const double d_m = result.quality_measured ? q.mean_distance : (n ? sum.mean_error / double(n) : 0);
  const auto measured = [&](double value) { return result.quality_measured ? json_number(value) : std::string(); };
  // The sequence row: mv_quant_bits empty, temporal_prediction_weight the count of extrapolated
  // P-meshes, mesh_lattice the count of snapped ones.
  size_t lattice_meshes = 0;
  for (const MeshStats& m : result.meshes) lattice_meshes += m.mesh_lattice ? 1 : 0;
  out << "sequence,all," << sum.bytes << ",," << sum.leaf_cells << "," << sum.zero_cells << "," << sum.mode_cells[0] << ","
      << sum.mode_cells[1] << "," << sum.mode_cells[2] << "," << json_number(sum.bits_intra) << ","
      << json_number(sum.bits_header) << "," << json_number(sum.bits_structure) << "," << json_number(sum.bits_modes)
      << "," << json_number(sum.bits_vectors) << "," << sum.order_bytes << "," << json_number(d_m) << ","
      << json_number(result.quality_measured ? q.max_error : sum.max_error) << "," << sum.mode_cells[3] << ","
      << sum.temporal_weight << "," << lattice_meshes << "," << measured(q.hausdorff) << "," << measured(q.rmse) << ","
      << measured(q.area_sum) << "," << measured(q.area_normalized) << "," << measured(q.karni_gotsman) << ","
      << intra_counts(result, " ") << "\n";
}

}  // namespace d3dmc::enc
