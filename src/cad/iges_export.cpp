// write_demo_part_iges_surfaces (fingerforge/cad/demo_parts.hpp): a demo part as IGES trimmed surfaces.
#include <BRepBndLib.hxx>
#include <BRep_Builder.hxx>
#include <Bnd_Box.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS_Compound.hxx>
#include <cmath>
#include <mutex>

#include "cad/demo_shapes.hpp"
#include "fingerforge/cad/demo_parts.hpp"
#include "fingerforge/core/error.hpp"

namespace fingerforge {

void write_demo_part_iges_surfaces(const std::string& name, const std::filesystem::path& path, bool drop_top_face) {
  static std::mutex m;  // XSTEP statics are process-wide
  std::lock_guard lock(m);
  const std::string target = path.string();
  const std::string part = demo_part(name).name;
  try {
    const TopoDS_Shape solid = detail::make_demo_shape(part);
    const double top = demo_solid_info(part).top_z_mm;
    BRep_Builder builder;
    TopoDS_Compound faces;
    builder.MakeCompound(faces);
    bool dropped = false;
    for (TopExp_Explorer e(solid, TopAbs_FACE); e.More(); e.Next()) {
      if (drop_top_face && !dropped) {
        Bnd_Box b;
        BRepBndLib::AddOptimal(e.Current(), b, false, false);
        double x0 = 0, y0 = 0, z0 = 0, x1 = 0, y1 = 0, z1 = 0;
        b.Get(x0, y0, z0, x1, y1, z1);
        if (std::abs(z0 - top) < 1e-6 && std::abs(z1 - top) < 1e-6) {
          dropped = true;
          continue;
        }
      }
      builder.Add(faces, e.Current());
    }
    FF_ASSERT(dropped == drop_top_face, "write_demo_part_iges_surfaces: no flat top face found");
    Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
    IGESControl_Controller::Init();
    IGESControl_Writer writer("MM", /*modecr=*/0);  // 0: trimmed surfaces, no B-rep solid
    writer.AddShape(faces);
    writer.ComputeModel();
    if (!writer.Write(target.c_str())) throw InputError(target + ": cannot write the IGES file");
  } catch (const Standard_Failure& e) {
    throw InputError(target + ": OpenCASCADE failed while writing IGES (" + e.GetMessageString() + ")");
  }
}

}  // namespace fingerforge
