// libFuzzer target for the OpenSim file readers: .sto/.mot (readStorage), .trc (readTrc) and
// OpenSim XML (parseXmlString, ExternalLoads). Any input must give a table or a clean exception,
// never a crash, hang or sanitizer report. The first byte picks the reader; the rest is the file.
// ./rtmsk fuzz seeds the corpus with the small .sto/.trc/.xml files of the reference data.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <fstream>
#include <string>

#include "rtmsk/io/external_loads.h"
#include "rtmsk/io/table.h"
#include "rtmsk/io/xml.h"

namespace {

std::string scratchFile(const char* ext) {
  return "/tmp/rtmsk_fuzz_files_" + std::to_string(::getpid()) + ext;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const int which = data[0] % 4;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  static const std::string sto = scratchFile(".sto"), trc = scratchFile(".trc"),
                           xml = scratchFile(".xml");
  try {
    if (which == 0 || which == 1) {
      std::ofstream(which == 0 ? sto : trc, std::ios::binary) << text;
      if (which == 0) {
        const rtmsk::io::Table t = rtmsk::io::readStorage(sto);
        if (t.values.size() != t.rows() * t.width()) __builtin_trap();
      } else {
        const rtmsk::io::MarkerTable t = rtmsk::io::readTrc(trc);
        (void)t;
      }
    } else if (which == 2) {
      const rtmsk::io::XmlDocument d = rtmsk::io::parseXmlString(text, "fuzz.xml");
      (void)d;
    } else {
      std::ofstream(xml, std::ios::binary) << text;
      const rtmsk::io::ExternalLoadsSpec s = rtmsk::io::readExternalLoads(xml);
      (void)s;
    }
  } catch (const std::exception&) {
    // Malformed files must end here, with a message.
  }
  return 0;
}
