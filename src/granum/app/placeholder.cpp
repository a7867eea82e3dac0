// replaced by the case-file and runner sources
namespace granum::app {}
