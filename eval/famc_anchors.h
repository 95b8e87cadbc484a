// The FAMC anchors: rate-distortion points of the MPEG-4 FAMC codec (ISO/IEC 14496-16 AMD2)
// measured outside this project, one famc-<sequence>.csv per sequence, and the lower envelope
// of its transforms on the KG axis ("FAMC's best transform at every KG").
#pragma once

#include <cstdint>
#include <istream>
#include <limits>
#include <string>
#include <vector>

#include "bjontegaard.h"
#include "pchip.h"

namespace d3dmc::eval {

// One row of famc-<sequence>.csv: codec,qcoord,frames,vertices,bytes,bpvf,kg,d_m.
struct FamcPoint {
  std::string codec;  // famc-dct, famc-ld, famc-lifting
  int qcoord = 0;     // coordinate quantization, bits
  size_t frames = 0, vertices = 0;
  uint64_t bytes = 0;  // the whole stream, first mesh included
  double bpvf = 0;
  double kg = 0;       // Karni-Gotsman error, %
  double d_m = 0;      // mean vertex distance, input units
};

// Throws std::runtime_error naming the source and line on a malformed file, and when the rows
// disagree on the frame or vertex count.
std::vector<FamcPoint> read_famc_csv(std::istream& in, const std::string& source);
std::vector<FamcPoint> read_famc_csv(const std::string& path);

// famc_root/famc-<sequence>.csv
std::string famc_csv_path(const std::string& famc_root, const std::string& sequence);

struct BestRate {
  double bpvf = std::numeric_limits<double>::quiet_NaN();  // NaN: no transform reaches this KG
  std::string codec;                                       // the transform with that rate
};

// The lower envelope of FAMC's transforms over KG. Each transform's rate is interpolated on its
// own points (PCHIP of log10 bpvf over log10 KG, as the BD-rate does); at a KG the envelope is
// the least rate of the transforms whose KG range holds it.
class FamcEnvelope {
 public:
  explicit FamcEnvelope(const std::vector<FamcPoint>& points);

  BestRate at(double kg) const;

  // The envelope as an RD curve (rate: bpvf, distortion: KG), for bd_rate: every KG of every
  // transform's points and every KG where two transforms cross, each with the least rate there.
  const std::vector<RdPoint>& curve() const { return curve_; }
  // The transform that is best at each point of curve().
  const std::vector<std::string>& curve_codecs() const { return curve_codecs_; }

  const std::vector<std::string>& codecs() const { return codecs_; }  // in file order
  size_t frames() const { return frames_; }
  size_t vertices() const { return vertices_; }

 private:
  struct Transform {
    std::string codec;
    Pchip log_rate;  // log10 bpvf over log10 KG
  };
  BestRate at_log(double x) const;

  std::vector<Transform> transforms_;
  std::vector<std::string> codecs_;
  std::vector<RdPoint> curve_;
  std::vector<std::string> curve_codecs_;
  size_t frames_ = 0, vertices_ = 0;
};

}  // namespace d3dmc::eval
