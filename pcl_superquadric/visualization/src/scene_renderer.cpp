/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/visualization/scene_renderer.h>
#include <pcl/superquadric/io/atomic_file.h>

#include "x_connection.h"
#include "scene_renderer_detail.h"

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
namespace visualization
{
using detail::cameraBasis;
using detail::planeCorners;
using detail::tessellate;

namespace
{
bool
planeIsDrawable (const SuperquadricPart &part)
{
  const Eigen::Vector3d &s = part.model.getSize ();
  return part.model.getTranslation ().allFinite () && part.model.getRotation ().allFinite () &&
         std::isfinite (s[0]) && std::isfinite (s[1]) && (s[0] > 0.0 || s[1] > 0.0);
}

/** Collects VTK error events of the objects it observes instead of letting VTK print them. Also observes
  * ExitEvent, which vtkXOpenGLRenderWindow invokes instead of calling abort () when it cannot find GLX or create
  * a context (it aborts only when nobody observes ExitEvent). */
class ErrorObserver : public vtkCommand
{
public:
  static ErrorObserver *
  New ()
  {
    return new ErrorObserver;
  }

  void
  Execute (vtkObject *, unsigned long event, void *data) override
  {
    if (event == vtkCommand::ExitEvent)
    {
      has_error = true;
      append ("VTK could not set up an OpenGL window on the X display");
      return;
    }
    if (event != vtkCommand::ErrorEvent)
      return;
    has_error = true;
    if (data)
      append (static_cast<const char *> (data));
  }

  void
  append (const std::string &text)
  {
    if (!message.empty ())
      message += "; ";
    message += text;
  }

  bool has_error {false};
  std::string message;
};

void
toVtkColor (const Color8 &c, double rgb[3])
{
  for (int k = 0; k < 3; ++k)
    rgb[k] = c[k] / 255.0;
}
} // namespace

SceneRenderer::SceneRenderer (const RenderOptions &options) : options_ (options) {}

void
SceneRenderer::addParts (const std::vector<SuperquadricPart> &parts)
{
  for (const SuperquadricPart &part : parts)
  {
    if (part.type == PartModelType::PLANE ? planeIsDrawable (part) : part.model.isValid ())
      parts_.push_back (part);
  }
}

void
SceneRenderer::clear ()
{
  points_.clear ();
  colors_.clear ();
  parts_.clear ();
}

bool
SceneRenderer::renderHere (Image &image, std::string &error) const
{
  // Our own checked connection, handed to VTK (see detail::XConnection for why VTK must not open one): it
  // outlives every VTK object below, which are destroyed in reverse order of declaration.
  std::string why;
  const std::unique_ptr<detail::XConnection> x = detail::XConnection::open (why);
  if (!x)
  {
    error = "cannot render: no X display usable for OpenGL (" + why +
            "); VTK needs one, run under a virtual X server, e.g. `xvfb-run -a <program> ...`";
    return false;
  }
  const auto x_failure = [&x] (const std::string &what) {
    return what + ": " + x->errors ();
  };

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground (options_.background.x (), options_.background.y (), options_.background.z ());

  // Cloud points: opaque, unlit, colour per point.
  if (!points_.empty ())
  {
    const vtkIdType n = static_cast<vtkIdType> (points_.size ());
    vtkNew<vtkPoints> points;
    points->SetDataTypeToFloat ();
    points->SetNumberOfPoints (n);
    vtkNew<vtkUnsignedCharArray> colors;
    colors->SetName ("colors");
    colors->SetNumberOfComponents (3);
    colors->SetNumberOfTuples (n);
    vtkNew<vtkIdTypeArray> connectivity;
    connectivity->SetNumberOfValues (n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      const Eigen::Vector3f &p = points_[static_cast<std::size_t> (i)];
      points->SetPoint (i, p.x (), p.y (), p.z ());
      const Color8 &c = colors_[static_cast<std::size_t> (i)];
      colors->SetTypedTuple (i, c.data ());
      connectivity->SetValue (i, i);
    }
    vtkNew<vtkIdTypeArray> offsets;
    offsets->SetNumberOfValues (n + 1);
    for (vtkIdType i = 0; i <= n; ++i)
      offsets->SetValue (i, i);
    vtkNew<vtkCellArray> vertices;
    vertices->SetData (offsets, connectivity);
    vtkNew<vtkPolyData> poly;
    poly->SetPoints (points);
    poly->SetVerts (vertices);
    poly->GetPointData ()->SetScalars (colors);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData (poly);
    mapper->SetColorModeToDirectScalars ();
    mapper->ScalarVisibilityOn ();
    vtkNew<vtkActor> actor;
    actor->SetMapper (mapper);
    actor->GetProperty ()->SetPointSize (static_cast<float> (options_.point_size));
    actor->GetProperty ()->LightingOff ();
    renderer->AddActor (actor);
  }

  // Parts: translucent surfaces in the colour of their label.
  const int n_eta = options_.surface_resolution_eta;
  const int n_omega = options_.surface_resolution_omega;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3d> normals;
  for (const SuperquadricPart &part : parts_)
  {
    double rgb[3];
    toVtkColor (labelColor (part.label), rgb);
    vtkNew<vtkPoints> points;
    vtkNew<vtkFloatArray> point_normals;
    point_normals->SetNumberOfComponents (3);
    vtkNew<vtkCellArray> polys;
    vtkNew<vtkCellArray> lines;
    if (part.type == PartModelType::PLANE)
    {
      const std::array<Eigen::Vector3d, 4> corners = planeCorners (part.model);
      const Eigen::Vector3d normal = part.model.getRotation ().col (2);
      for (const Eigen::Vector3d &c : corners)
      {
        points->InsertNextPoint (c.x (), c.y (), c.z ());
        point_normals->InsertNextTuple3 (normal.x (), normal.y (), normal.z ());
      }
      const vtkIdType quad[4] = {0, 1, 2, 3};
      polys->InsertNextCell (4, quad);
      const vtkIdType loop[5] = {0, 1, 2, 3, 0};
      lines->InsertNextCell (5, loop);
    }
    else
    {
      tessellate (part.model, n_eta, n_omega, vertices, &normals);
      for (std::size_t i = 0; i < vertices.size (); ++i)
      {
        const Eigen::Vector3d &v = vertices[i];
        const Eigen::Vector3d &nv = normals[i];
        points->InsertNextPoint (v.x (), v.y (), v.z ());
        if (nv.allFinite ())
          point_normals->InsertNextTuple3 (nv.x (), nv.y (), nv.z ());
        else
          point_normals->InsertNextTuple3 (0.0, 0.0, 1.0);
      }
      for (int i = 0; i < n_eta; ++i)
        for (int j = 0; j < n_omega; ++j)
        {
          const vtkIdType a = static_cast<vtkIdType> (i) * n_omega + j;
          const vtkIdType b = static_cast<vtkIdType> (i) * n_omega + (j + 1) % n_omega;
          const vtkIdType c = static_cast<vtkIdType> (i + 1) * n_omega + (j + 1) % n_omega;
          const vtkIdType d = static_cast<vtkIdType> (i + 1) * n_omega + j;
          // Counter-clockwise seen from outside: east (omega) x north (eta) is the outward normal.
          if (i > 0)
          {
            const vtkIdType t0[3] = {a, b, c};
            polys->InsertNextCell (3, t0);
          }
          if (i + 1 < n_eta)
          {
            const vtkIdType t1[3] = {a, c, d};
            polys->InsertNextCell (3, t1);
          }
        }
    }
    vtkNew<vtkPolyData> surface;
    surface->SetPoints (points);
    surface->SetPolys (polys);
    surface->GetPointData ()->SetNormals (point_normals);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData (surface);
    mapper->ScalarVisibilityOff ();
    vtkNew<vtkActor> actor;
    actor->SetMapper (mapper);
    vtkProperty *property = actor->GetProperty ();
    property->SetColor (rgb);
    property->SetOpacity (options_.surface_opacity);
    property->SetAmbient (0.25);
    property->SetDiffuse (0.75);
    property->SetSpecular (0.25);
    property->SetSpecularPower (20.0);
    property->BackfaceCullingOff ();
    renderer->AddActor (actor);

    if (lines->GetNumberOfCells () > 0)
    {
      vtkNew<vtkPolyData> outline;
      outline->SetPoints (points);
      outline->SetLines (lines);
      vtkNew<vtkPolyDataMapper> outline_mapper;
      outline_mapper->SetInputData (outline);
      outline_mapper->ScalarVisibilityOff ();
      vtkNew<vtkActor> outline_actor;
      outline_actor->SetMapper (outline_mapper);
      outline_actor->GetProperty ()->SetColor (0.7 * rgb[0], 0.7 * rgb[1], 0.7 * rgb[2]);
      outline_actor->GetProperty ()->SetLineWidth (2.0f);
      outline_actor->GetProperty ()->LightingOff ();
      renderer->AddActor (outline_actor);
    }
  }

  const Camera camera = getCamera ();
  Eigen::Vector3d d, u, r;
  if (!cameraBasis (camera, d, u, r))
  {
    error = "degenerate camera (position equals focal point, or view up parallel to the viewing direction)";
    return false;
  }
  vtkCamera *vtk_camera = renderer->GetActiveCamera ();
  vtk_camera->SetPosition (camera.position.data ());
  vtk_camera->SetFocalPoint (camera.focal_point.data ());
  vtk_camera->SetViewUp (u.data ());
  vtk_camera->SetViewAngle (camera.view_angle);
  renderer->ResetCameraClippingRange ();

  // Order-independent translucency: depth peeling needs alpha bit planes and no multisampling.
  renderer->SetUseDepthPeeling (true);
  renderer->SetMaximumNumberOfPeels (16);
  renderer->SetOcclusionRatio (0.0);

  vtkNew<ErrorObserver> observer;
  vtkNew<vtkRenderWindow> window;
  window->AddObserver (vtkCommand::ErrorEvent, observer);
  window->AddObserver (vtkCommand::ExitEvent, observer);
  window->SetDisplayId (x->display ());
  window->SetOffScreenRendering (1);
  window->SetMultiSamples (0);
  window->SetAlphaBitPlanes (1);
  window->SetSize (options_.width, options_.height);
  window->AddRenderer (renderer);
  // Window and context first, on their own, so that failures are reported before anything is drawn. (Not
  // vtkRenderWindow::SupportsOpenGL (): it probes with a second, unobserved window, which calls abort () when
  // GLX fails. XConnection::open () has checked GLX and context creation already; VTK reports an OpenGL older
  // than 3.2 as an ErrorEvent here.)
  auto *gl_window = vtkOpenGLRenderWindow::SafeDownCast (window);
  if (gl_window == nullptr)
  {
    error = "VTK has no OpenGL render window backend";
    return false;
  }
  // After each step: did the X connection fail, or did VTK report an error?
  auto step_failed = [&] (const char *x_message, const std::string &vtk_message) {
    x->sync ();
    if (x->failed ())
      error = x_failure (x_message);
    else if (observer->has_error)
      error = vtk_message + observer->message;
    else
      return false;
    return true;
  };
  gl_window->Initialize ();
  if (step_failed ("cannot render: the X display failed while setting up OpenGL",
                   "the X display does not provide a usable OpenGL (3.2 or newer) context: "))
    return false;
  window->Render ();
  if (step_failed ("VTK rendering failed", "VTK rendering failed: "))
    return false;

  vtkNew<vtkWindowToImageFilter> grab;
  grab->AddObserver (vtkCommand::ErrorEvent, observer);
  grab->SetInput (window);
  grab->SetInputBufferTypeToRGB ();
  grab->ReadFrontBufferOff ();
  grab->Update ();
  vtkImageData *frame = grab->GetOutput ();
  int dims[3] = {0, 0, 0};
  if (frame)
    frame->GetDimensions (dims);
  x->sync ();
  if (x->failed ())
  {
    error = x_failure ("could not read the rendered image back");
    return false;
  }
  if (observer->has_error || !frame || dims[0] != options_.width || dims[1] != options_.height ||
      frame->GetNumberOfScalarComponents () != 3 || frame->GetScalarType () != VTK_UNSIGNED_CHAR)
  {
    error = "could not read the rendered image back" + (observer->message.empty () ? std::string () :
                                                           ": " + observer->message);
    return false;
  }
  image.width = dims[0];
  image.height = dims[1];
  image.rgb.resize (3 * static_cast<std::size_t> (image.width) * image.height);
  const auto *src = static_cast<const std::uint8_t *> (frame->GetScalarPointer ());
  const std::size_t row_bytes = 3 * static_cast<std::size_t> (image.width);
  // VTK's rows start at the bottom.
  for (int row = 0; row < image.height; ++row)
    std::memcpy (image.rgb.data () + row * row_bytes, src + (image.height - 1 - row) * row_bytes, row_bytes);
  return true;
}

bool
SceneRenderer::writePNG (const std::string &path, const Image &image, std::string &error)
{
  error.clear ();
  if (image.width < 1 || image.height < 1 ||
      image.rgb.size () != 3 * static_cast<std::size_t> (image.width) * image.height)
  {
    error = "invalid image";
    return false;
  }
  vtkNew<vtkImageData> data;
  data->SetDimensions (image.width, image.height, 1);
  data->AllocateScalars (VTK_UNSIGNED_CHAR, 3);
  auto *dst = static_cast<std::uint8_t *> (data->GetScalarPointer ());
  const std::size_t row_bytes = 3 * static_cast<std::size_t> (image.width);
  for (int row = 0; row < image.height; ++row)
    std::memcpy (dst + (image.height - 1 - row) * row_bytes, image.rgb.data () + row * row_bytes, row_bytes);

  return writeFileAtomically (
      path,
      [&] (const std::string &tmp) {
        vtkNew<ErrorObserver> observer;
        vtkNew<vtkPNGWriter> writer;
        writer->AddObserver (vtkCommand::ErrorEvent, observer);
        writer->SetFileName (tmp.c_str ());
        writer->SetInputData (data);
        writer->Write ();
        if (observer->has_error || writer->GetErrorCode () != 0)
        {
          error = "could not write PNG file '" + path + "'" +
                  (observer->message.empty () ? std::string () : ": " + observer->message);
          return false;
        }
        return true;
      },
      error);
}

bool
SceneRenderer::renderToPNG (const std::string &path, std::string &error) const
{
  Image image;
  if (!renderToImage (image, error))
    return false;
  return writePNG (path, image, error);
}

} // namespace visualization
} // namespace superquadric
} // namespace pcl
