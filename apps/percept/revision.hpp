// The code revision of this build (`git describe --always --dirty` when it was built), written into
// summary.json and into the provenance of trained tables.
#pragma once

namespace percept::cli {
const char* code_revision();
}
