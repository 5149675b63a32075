// The pieces citybench's report is assembled from: a Markdown table or CSV file described by its columns
// (a header and how to print one row's cell), frame statistics (median and range over frames), formats.
#pragma once

#include "bench_report.h"

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace city::report {

// A table column: its header and its cell for one row.
template <class Row> struct Column {
    std::string header;
    std::function<std::string(const Row&)> cell;
};

template <class Row> using Columns = std::vector<Column<Row>>;

// "| a | b |\n|---|---|\n" and one line per row.
template <class Row>
void markdownTable(std::ostream& md, const Columns<Row>& columns, const std::vector<Row>& rows) {
    md << "|";
    for (const Column<Row>& c : columns)
        md << " " << c.header << " |";
    md << "\n|";
    for (size_t k = 0; k < columns.size(); ++k)
        md << "---|";
    md << "\n";
    for (const Row& row : rows) {
        md << "|";
        for (const Column<Row>& c : columns)
            md << " " << c.cell(row) << " |";
        md << "\n";
    }
}

// The header line of a CSV file with these columns, and one line per row.
template <class Row> void csvHeader(std::ostream& csv, const Columns<Row>& columns) {
    for (size_t k = 0; k < columns.size(); ++k)
        csv << (k ? "," : "") << columns[k].header;
    csv << "\n";
}
template <class Row>
void csvRows(std::ostream& csv, const Columns<Row>& columns, const std::vector<Row>& rows) {
    for (const Row& row : rows) {
        for (size_t k = 0; k < columns.size(); ++k)
            csv << (k ? "," : "") << columns[k].cell(row);
        csv << "\n";
    }
}

struct Range {
    double min = 0, median = 0, max = 0;
    size_t count = 0;
};
Range range(std::vector<double> v);

using Field = std::function<double(const BenchFrame&)>;
Range over(const std::vector<BenchFrame>& frames, const Field& field);

bool haveCounters(const std::vector<BenchFrame>& frames);
bool haveCompute(const std::vector<BenchFrame>& frames);
// The median of a counter field, or "–" when the frames carry no counters.
std::string counterCell(const std::vector<BenchFrame>& frames, const Field& field);

std::string med(const Range& r, int decimals);
std::string mmm(const Range& r, int decimals); // "median [min–max]"
std::string bytesText(uint64_t bytes);
std::string plain(double value, int precision = 6); // as an ostream prints it (CSV)

void writeFile(const std::filesystem::path& file, const std::string& text); // via a temporary, renamed

std::vector<const BenchSweepRow*> rowsOf(const BenchData& data, const std::string& sweep,
                                         const std::string& scene = "");
std::vector<std::string> scenesOf(const BenchData& data, const std::string& sweep);

// The frame fields the tables and plots share.
extern const Field kColumnWall, kReferenceWall, kColumnGpu, kReferenceGpu, kRatioWall, kRatioGpu, kColumnFpp,
    kReferenceFpp, kMismatchModelled, kInteriorModelled, kMismatchOriginal, kInteriorOriginal, kPasses,
    kComputeWall, kRatioCompute, kComputeChanged, kCells, kTests, kSpans, kChanged, kTexturedWall, kFloorWall,
    kTexturedOverReference, kTexturedOverFloor;

} // namespace city::report
