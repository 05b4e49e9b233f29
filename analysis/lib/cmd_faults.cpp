// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze faults: shear-band (fault) detection and tracking.
// Early skeleton: argument parsing only (full implementation follows).
#include "commands.h"
#include "errors.h"

#include <iostream>
#include <string>

namespace bga {

int cmd_faults(int argc, char** argv)
{
    std::string out, strain;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--out" && i + 1 < argc) out = argv[++i];
        else if (a == "--strain" && i + 1 < argc) strain = argv[++i];
        else if (a == "--fractures" && i + 1 < argc) ++i;
        else throw UsageError("faults: unexpected argument " + a);
    }
    if (out.empty() || strain.empty())
        throw UsageError("usage: bondgran-analyze faults --strain DIR [--fractures FILE] --out DIR");
    std::cerr << "faults: not implemented yet\n";
    return 1;
}

} // namespace bga
