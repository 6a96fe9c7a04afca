#include "ffConstraintValidation.h"
#include "ffInputError.h"

#include <gtest/gtest.h>

#include <string>

namespace
{
using foldfree::PointMatrix;

// Runs `check` and returns the InputError message, failing the test if nothing is thrown.
template <typename TCheck>
std::string
InputErrorOf(TCheck && check)
{
  try
  {
    check();
  }
  catch (const foldfree::InputError & error)
  {
    return error.what();
  }
  ADD_FAILURE() << "expected InputError";
  return {};
}

PointMatrix<3>
Tetrahedron()
{
  PointMatrix<3> points(5, 3);
  points << 0, 0, 0, 10, 0, 0, 0, 10, 0, 0, 0, 10, 3, 4, 5;
  return points;
}
} // namespace

TEST(ConstraintValidation, AcceptsAWellSpreadSet)
{
  EXPECT_NO_THROW(foldfree::ValidateConstraintPoints<3>(Tetrahedron(), "source landmarks"));
  EXPECT_NO_THROW(foldfree::ValidateConstraintPairs<3>(Tetrahedron(), Tetrahedron()));
}

TEST(ConstraintValidation, NamesCoincidentPoints)
{
  PointMatrix<3> points = Tetrahedron();
  points.row(4) = points.row(1);
  const std::string message = InputErrorOf([&] { foldfree::ValidateConstraintPoints<3>(points, "source landmarks"); });
  EXPECT_NE(message.find("source landmarks"), std::string::npos) << message;
  // 1-based, as a user counts the rows of a landmark file: rows 2 and 5.
  EXPECT_NE(message.find("points 2 and 5 coincide"), std::string::npos) << message;
}

TEST(ConstraintValidation, RejectsCoplanarAndCollinearSets)
{
  PointMatrix<3> coplanar(6, 3);
  coplanar << 0, 0, 5, 10, 0, 5, 0, 10, 5, 10, 10, 5, 3, 7, 5, 8, 1, 5;
  std::string message = InputErrorOf([&] { foldfree::ValidateConstraintPoints<3>(coplanar, "target landmarks"); });
  EXPECT_NE(message.find("lie on one plane"), std::string::npos) << message;
  EXPECT_NE(message.find("target landmarks"), std::string::npos) << message;

  PointMatrix<2> collinear(4, 2);
  collinear << 0, 0, 1, 2, 2, 4, -3, -6;
  message = InputErrorOf([&] { foldfree::ValidateConstraintPoints<2>(collinear, "source landmarks"); });
  EXPECT_NE(message.find("lie on one line"), std::string::npos) << message;

  PointMatrix<3> collinear3(4, 3);
  collinear3 << 0, 0, 0, 1, 1, 1, 2, 2, 2, 5, 5, 5;
  message = InputErrorOf([&] { foldfree::ValidateConstraintPoints<3>(collinear3, "source landmarks"); });
  EXPECT_NE(message.find("lie on one plane"), std::string::npos) << message;
}

TEST(ConstraintValidation, RejectsTooFewPointsNaNAndCountMismatch)
{
  const PointMatrix<3> three = Tetrahedron().topRows(3);
  std::string message = InputErrorOf([&] { foldfree::ValidateConstraintPoints<3>(three, "source landmarks"); });
  EXPECT_NE(message.find("at least 4"), std::string::npos) << message;

  PointMatrix<3> withNaN = Tetrahedron();
  withNaN(2, 1) = std::nan("");
  message = InputErrorOf([&] { foldfree::ValidateConstraintPoints<3>(withNaN, "source landmarks"); });
  EXPECT_NE(message.find("point 3"), std::string::npos) << message;
  EXPECT_NE(message.find("NaN"), std::string::npos) << message;

  PointMatrix<3> withInf = Tetrahedron();
  withInf(0, 0) = INFINITY;
  EXPECT_THROW(foldfree::ValidateConstraintPoints<3>(withInf, "source landmarks"), foldfree::InputError);

  const PointMatrix<3> four = Tetrahedron().topRows(4);
  message = InputErrorOf([&] { foldfree::ValidateConstraintPairs<3>(Tetrahedron(), four); });
  EXPECT_NE(message.find("count mismatch: 5 source points but 4 target points"), std::string::npos) << message;
}

// A coordinate of 1e300 made every other pair look coincident (the closeness test is relative to the extent).
TEST(ConstraintValidation, RefusesCoordinatesNoImageHasInsteadOfCallingPointsCoincident)
{
  PointMatrix<3> points = Tetrahedron();
  points(2, 1) = 1e300;
  const std::string message = InputErrorOf([&] { foldfree::ValidateConstraintPoints<3>(points, "target landmarks"); });
  EXPECT_NE(message.find("target landmarks: point 3 has a coordinate beyond 1e12"), std::string::npos) << message;
  EXPECT_EQ(message.find("coincide"), std::string::npos) << message;
  points(2, 1) = 1e6; // large (a metre in micrometres), but a coordinate
  EXPECT_NO_THROW(foldfree::ValidateConstraintPoints<3>(points, "target landmarks"));
}
