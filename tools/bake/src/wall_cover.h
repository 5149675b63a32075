// Covering one vertical wall face (given by its outline edges in the face's plane) with vertical
// rectangles ("strips"). Internal to the extractor; see wall_cover.cpp.
#pragma once

#include <glm/vec2.hpp>

#include <vector>

namespace city::detail {

// One outline edge of a face: in-plane coordinates (u along the wall, y up) and the ground position
// (x, z) of both ends, so that strip ends can be placed on the true footprint.
struct CoverEdge {
    double u0, y0, u1, y1;
    glm::dvec2 p0, p1;
    unsigned face; // which polygon of the face it bounds (edges of one polygon come consecutively)
};

// A vertical rectangle covering the face between u0 and u1 (u0 < u1) from ybot to ytop. p0 and p1 are the
// footprint points at u0 and u1 (adjacent strips of a face share their common end point exactly).
struct CoverStrip {
    double u0, u1;
    glm::dvec2 p0, p1;
    double ybot, ytop;
    double coveredArea; // area of the rectangle inside the face's outline (in-plane)
    double maxOutside;  // how far (metres) the rectangle reaches outside the outline at most
    double top0 = 0, top1 = 0; // the top at u0 and at u1 (both ytop for a rectangle; ytop is the higher)
};

struct CoverScratch {
    std::vector<double> breaks;
    std::vector<unsigned> order, active;
    struct Crossing {
        unsigned face;
        double y;
        unsigned edge;
    };
    std::vector<Crossing> crossings;
    struct Interval {
        double lo, hi;
        unsigned loEdge, hiEdge;
    };
    std::vector<Interval> intervals;
    struct Slab {
        double a, b;
        int bot, top; // edge indices, -1 when the slab is outside the face
    };
    std::vector<Slab> slabs;
};

// Covers the face made of the polygons whose edges are `edges` (every edge of every polygon, tagged with
// its polygon; the face is their union, so T-junctions, overlaps and slivers do no harm) with strips: in
// each strip the outline's top (and bottom) varies by at most tolerance + under, the rectangle reaches at
// most `tolerance` above the lowest top (below the highest bottom) and stays at most `under` below the
// highest top (above the lowest bottom), and the footprint bends away from the strip's chord by at most
// `tolerance`. (under = tolerance: the rectangle deviates from the outline by at most the tolerance both
// ways.) Where a vertical line meets the face in several intervals only the lowest one is covered. Strips
// narrower than minWidth or lower than minHeight are dropped. With `fromHighU` the strips are laid out
// starting at the high-u end (so that the two faces of a back-to-back wall, whose u axes run opposite
// ways, get the same strips). Strips are appended to `out` in increasing u. `edges` is modified.
// maxStrips (0: no limit) bounds the strips the height band needs (the outline's total rise and fall over
// the band): a taller face gets a wider band (more uncovered, never more outside); returns true then.
// Steps and footprint bends may still add a strip each (bounded by the face's corners).
// slopedTops: each strip's top is the chord from the outline's top at its start to its top at its end (a
// gable's half is one strip), within `tolerance` above and below the outline's top at its corners; only
// the bottom keeps the band (`under` below it). The strips then are trapezoids (top0, top1).
bool coverFace(std::vector<CoverEdge>& edges, double tolerance, double under, double minWidth, double minHeight, bool fromHighU,
               size_t maxStrips, CoverScratch& scratch, std::vector<CoverStrip>& out, bool slopedTops = false);

} // namespace city::detail
