// Writes a small particle set with known fields as a VTU series, for
// tests/py/test_vtu_roundtrip.py, which reads it back with VTK's own reader.
// Usage: vtu_sample_writer OUTDIR  ->  OUTDIR/sample.pvd, OUTDIR/sample/sample_000{0,1}.vtu
//
// Every value is exact in binary or a single correctly rounded operation, so the
// Python side recomputes it bit for bit whether or not the compiler fuses a*b+c
// into an FMA. Keep the formulas in step with the test.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "core/particle_set.hpp"
#include "io/vtu_writer.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTDIR\n", argv[0]);
    return 1;
  }
  try {
    const std::filesystem::path out = argv[1];
    std::filesystem::create_directories(out / "sample");
    mpspd::ParticleSet set("sample");
    const int velocity = set.add_real("velocity", 3);
    const int pressure = set.add_real("pressure", 1);
    const int hidden = set.add_real("hidden", 1, mpspd::kFieldCheckpoint);  // must not be in the VTU
    const int type = set.add_int("type");
    const std::size_t n = 1000;
    set.resize(n);
    mpspd::io::PvdSeries pvd((out / "sample.pvd").string());
    const double times[] = {0.0, 0.05};
    for (int step = 0; step < 2; ++step) {
      for (std::size_t k = 0; k < n; ++k) {
        const double i = double(k);
        set.set_position(k, {0.0625 * double(k % 10) + 0.03125, 0.0625 * double((k / 10) % 10) + 0.03125,
                             0.0625 * double(k / 100) + 0.03125});
        set.real(velocity, 0)[k] = i * 0.5;
        set.real(velocity, 1)[k] = -i * 0.25;
        set.real(velocity, 2)[k] = i / 3.0;
        set.real(pressure)[k] = 1000.0 + i * 0.125 * (step + 1);
        set.real(hidden)[k] = -1;
        set.integer(type)[k] = int(k % 4) - 1;
      }
      const std::string name = "sample/sample_000" + std::to_string(step) + ".vtu";
      mpspd::io::write_vtu((out / name).string(), set, times[step]);
      pvd.add(times[step], name);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vtu_sample_writer: %s\n", e.what());
    return 2;
  }
}
