from glob import glob

from setuptools import find_packages, setup

package_name = "eaxle_tv"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["config/*.yaml", "py.typed"]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{package_name}"]),
        (f"share/{package_name}", ["package.xml"]),
        (f"lib/{package_name}", ["scripts/allocator"]),
        (f"share/{package_name}/config", glob(f"{package_name}/config/*.yaml")),
    ],
    python_requires=">=3.10",
    install_requires=["eaxle_params", "eaxle_model", "eaxle_plant", "eaxle_runtime", "numpy>=1.26", "numba>=0.59"],
    zip_safe=True,
    maintainer="eaxle maintainers",
    maintainer_email="maintainers@users.noreply.eaxle.example",
    description="Torque vectoring of the eaxle axle",
    license="Apache-2.0",
    tests_require=["pytest"],
)
