// The subcommands: each declares its flags on the App (bound to its options struct, options/,
// which owns the defaults) and runs. One file each: cmd_NAME.cpp.
#pragma once

#include "base/context.hpp"
#include "options/bake.hpp"
#include "options/catalog.hpp"
#include "options/convert.hpp"
#include "options/info.hpp"
#include "options/render.hpp"
#include "options/sample.hpp"

namespace CLI {
class App;
}

namespace md2tool {

CLI::App* register_info(CLI::App& app, InfoOptions& o);
int run_info(const InfoOptions& o, Context& ctx);

CLI::App* register_convert(CLI::App& app, ConvertOptions& o);
int run_convert(const ConvertOptions& o, Context& ctx);

CLI::App* register_bake(CLI::App& app, BakeOptions& o);
int run_bake(const BakeOptions& o, Context& ctx);

CLI::App* register_render(CLI::App& app, RenderCmdOptions& o);
int run_render(const RenderCmdOptions& o, Context& ctx);

CLI::App* register_catalog(CLI::App& app, CatalogOptions& o);
int run_catalog(const CatalogOptions& o, Context& ctx);

CLI::App* register_sample(CLI::App& app, SampleOptions& o);
int run_sample(const SampleOptions& o, Context& ctx);

}  // namespace md2tool
