#pragma once
// The muscle definitions of the ANSYS hex tongue, as stored in two APDL macro files (ArtiSynth models package):
//  * CreateMuscles.mac: `muscleName(k) = 'NAME'`, then per muscle `ESEL,S|A,ELEM,,start[,end[,inc]]` lines closed
//    by `CM,NAME,ELEM` (an element component).
//  * Fibers.mac: `FIBER(i,j,k)=node` (node i of fibre j of muscle k, 1-based ANSYS node ids),
//    `NB_NODES_FIBER(j,k)=n`, `NB_FIBERS(k)=n`.
// Only the APDL subset these files contain is accepted: '!' comments, blank lines, `/NOPR`, `*DIM,...`, scalar
// assignments `name = number`, the array assignments above, `ESEL,S|A,ELEM,,...`, `ESEL,NONE`, `CM,NAME,ELEM` and `CMGRP,NAME,A,B,...`.
// Anything else is an InputError naming the file and the 1-based line.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace vtrecon {

struct MuscleElementSets {
  std::vector<std::string> names;                        // muscleName(k), k = 1..n, in file order
  std::map<std::string, std::vector<int>> elements;      // component name -> 1-based ANSYS element ids, sorted
  std::map<std::string, std::vector<std::string>> groups;  // CMGRP name -> member components
};

// Reads CreateMuscles.mac. Throws InputError (file:line) for unparsable lines, a CM before any ESEL, an element
// range with end < start or inc < 1, and a duplicate component name.
MuscleElementSets read_muscle_element_sets(const std::filesystem::path& file);

// fibres[k][j] = node ids (1-based, as in the file) of fibre j of muscle k (0-based k, j).
struct MuscleFibres {
  std::vector<std::vector<std::vector<int>>> fibres;
};

// Reads Fibers.mac. Throws InputError (file:line) for unparsable lines, indices < 1, a fibre whose node count
// disagrees with NB_NODES_FIBER, a fibre with a gap in its node indices, or a muscle whose fibre count disagrees
// with NB_FIBERS.
MuscleFibres read_muscle_fibres(const std::filesystem::path& file);

}  // namespace vtrecon
