// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze fractures: statistics of bondgran/fracture event files.
// Early skeleton: argument parsing only (full implementation follows).
#include "commands.h"
#include "errors.h"

#include <iostream>
#include <string>

namespace bga {

int cmd_fractures(int argc, char** argv)
{
    std::string out, file;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--out" && i + 1 < argc) out = argv[++i];
        else if ((a == "--interval" || a == "--strain") && i + 1 < argc) ++i;
        else if (!a.empty() && a[0] == '-') throw UsageError("fractures: unknown option " + a);
        else file = a;
    }
    if (out.empty() || file.empty())
        throw UsageError("usage: bondgran-analyze fractures [--interval STEPS] [--strain DIR] --out DIR FILE");
    std::cerr << "fractures: not implemented yet\n";
    return 1;
}

} // namespace bga
