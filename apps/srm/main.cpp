/*********************************************************************
 * SRM toolkit: semantic road maps for autonomous exploration (BSD-3-Clause).
 *********************************************************************/

// The `srm` command-line program. Subcommands:
//   srm maps [--resolution R] [--render DIR] [--export DIR]   the embedded test maps and their statistics

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "srm/Exceptions.h"
#include "srm/MapIO.h"
#include "srm/evaluation/EmbeddedMaps.h"
#include "srm/evaluation/MapSpec.h"
#include "srm/evaluation/Render.h"

namespace
{
    struct MapsOptions
    {
        double resolution{0.05};
        std::string renderDir;
        std::string exportDir;
        int scale{2};
    };

    int runMaps(const MapsOptions &options)
    {
        namespace ev = srm::evaluation;
        if (!options.renderDir.empty())
            std::filesystem::create_directories(options.renderDir);
        if (!options.exportDir.empty())
            std::filesystem::create_directories(options.exportDir);
        std::printf("%-6s %-10s %8s %10s %10s %6s %12s  %s\n", "map", "cells", "res[m]", "footprint", "free[m2]",
                    "rooms", "connections", "description");
        for (const auto &name : ev::embeddedMapNames())
        {
            const ev::RenderedMap rendered = ev::renderEmbeddedMap(name, options.resolution);
            const ev::MapStatistics stats = ev::computeStatistics(rendered);
            const auto &g = rendered.map.geometry;
            const std::string cells = std::to_string(g.width) + "x" + std::to_string(g.height);
            std::printf("%-6s %-10s %8.3f %10.1f %10.1f %6zu %12zu  %s\n", name.c_str(), cells.c_str(), g.resolution,
                        rendered.footprintArea, stats.freeArea, stats.roomCount, stats.connectionCount,
                        rendered.description.c_str());
            if (!options.renderDir.empty())
            {
                ev::PreviewOptions preview;
                preview.scale = options.scale;
                const auto path = (std::filesystem::path(options.renderDir) / (name + ".png")).string();
                ev::previewCanvas(rendered, preview).save(path);
            }
            if (!options.exportDir.empty())
            {
                const std::filesystem::path dir(options.exportDir);
                srm::saveMap((dir / (name + ".yaml")).string(), rendered.map);
                srm::saveLabelMap((dir / (name + "_labels.yaml")).string(), rendered.labels);
            }
        }
        if (!options.renderDir.empty())
            std::printf("previews written to %s\n", options.renderDir.c_str());
        if (!options.exportDir.empty())
            std::printf("map_server maps and label layers written to %s\n", options.exportDir.c_str());
        return 0;
    }
}  // namespace

int main(int argc, char **argv)
{
    CLI::App app{"SRM toolkit: semantic road maps for autonomous exploration of indoor environments"};
    app.require_subcommand(1);

    MapsOptions maps;
    auto *mapsCmd = app.add_subcommand("maps", "List the embedded test maps (map1..map4) with their statistics: size "
                                               "in cells, resolution, footprint and free area [m^2], rooms and "
                                               "connections; optionally render PNG previews");
    mapsCmd->add_option("--resolution", maps.resolution, "Rendering resolution [m/cell]")
        ->check(CLI::Range(0.005, 1.0))
        ->capture_default_str();
    mapsCmd->add_option("--render", maps.renderDir, "Write one preview PNG per map into this folder");
    mapsCmd->add_option("--export", maps.exportDir,
                        "Write each map as a ROS map_server map (NAME.yaml + NAME.pgm) and its ground-truth label "
                        "layer (NAME_labels.yaml + NAME_labels.pgm) into this folder");
    mapsCmd->add_option("--scale", maps.scale, "Pixels per cell in the previews")
        ->check(CLI::Range(1, 8))
        ->capture_default_str();

    try
    {
        app.parse(argc, argv);
    }
    catch (const CLI::ParseError &e)
    {
        return app.exit(e);
    }

    try
    {
        if (mapsCmd->parsed())
            return runMaps(maps);
    }
    catch (const srm::Exception &e)
    {
        std::cerr << "srm: " << e.what() << "\n";
        return 1;
    }
    catch (const std::exception &e)
    {
        std::cerr << "srm: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
